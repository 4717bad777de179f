# Tests of a road in sections: a synthetic road whose second half is four times rougher (its
# sections' intervals separate, the restriction lands on the rough half), named sections from
# the manifest, bad [[section]] tables.
trackride_add_test_binary(sections_tests sections_test.cc)
