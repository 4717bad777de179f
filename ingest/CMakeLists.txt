add_library(trackride_ingest ingest.cc manifest.cc resample.cc)
target_link_libraries(trackride_ingest PUBLIC trackride_core PRIVATE tomlplusplus::tomlplusplus)
trackride_target_defaults(trackride_ingest)
trackride_sanitizer_o0(trackride_ingest HOT resample.cc)
