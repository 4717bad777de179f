# Benchmark csv_read: placeholder until its owner adds it.
