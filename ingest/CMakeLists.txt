# Placeholder until the stage library lands; its owner replaces this file.
add_library(trackride_ingest INTERFACE)
target_link_libraries(trackride_ingest INTERFACE trackride_core)
