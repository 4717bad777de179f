# Tests of ingest: placeholder until its owner adds them.
