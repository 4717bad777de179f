# Placeholder until the stage library lands; its owner replaces this file.
add_library(trackride_synth INTERFACE)
target_link_libraries(trackride_synth INTERFACE trackride_core)
