# Placeholder until the stage library lands; its owner replaces this file.
add_library(trackride_fit INTERFACE)
target_link_libraries(trackride_fit INTERFACE trackride_core)
