# The command line as a user meets it: messages, units of speed, numbers for people, and the
# worked examples of docs/formats.md.
trackride_add_test_binary(cli_tests messages_test.cc formats_doc_test.cc option_names_test.cc
  library_quantities_test.cc)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json)
