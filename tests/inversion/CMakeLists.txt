# Tests of inversion: placeholder until its owner adds them.
