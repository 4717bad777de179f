# Tests of vehicle_response: placeholder until its owner adds them.
