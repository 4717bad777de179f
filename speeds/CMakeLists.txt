# speeds/: acceptability criteria and vehicle classes as data, the kinematic scans, the speed
# search and its artefact. Stands on core/ alone: vehicle models arrive through ResponseModel.
add_library(trackride_speeds criteria.cc vehicle_class.cc kinematic.cc search.cc profile.cc table.cc)
target_link_libraries(trackride_speeds PUBLIC trackride_core)
trackride_target_defaults(trackride_speeds)
trackride_unity_build(trackride_speeds)
