# Benchmark response: placeholder until its owner adds it.
