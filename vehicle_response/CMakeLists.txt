# Placeholder until the stage library lands; its owner replaces this file.
add_library(trackride_vehicle_response INTERFACE)
target_link_libraries(trackride_vehicle_response INTERFACE trackride_core)
