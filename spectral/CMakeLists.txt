# Placeholder until the stage library lands; its owner replaces this file.
add_library(trackride_spectral INTERFACE)
target_link_libraries(trackride_spectral INTERFACE trackride_core)
