# Placeholder until the stage library lands; its owner replaces this file.
add_library(trackride_inversion INTERFACE)
target_link_libraries(trackride_inversion INTERFACE trackride_core)
