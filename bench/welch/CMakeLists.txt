# Benchmark welch: placeholder until its owner adds it.
