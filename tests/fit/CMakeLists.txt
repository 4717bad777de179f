# Tests of fit: placeholder until its owner adds them.
