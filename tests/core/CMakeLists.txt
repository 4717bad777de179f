# Tests of core: placeholder until its owner adds them.
