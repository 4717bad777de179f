# Tests of synth: placeholder until its owner adds them.
