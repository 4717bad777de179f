# Tests of spectral: placeholder until its owner adds them.
