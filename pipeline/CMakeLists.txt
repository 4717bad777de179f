# pipeline/: the layer that composes the stages (the vehicle models seen by the speed search).
# It is the only library that includes more than one stage.
add_library(trackride_pipeline vehicle_model.cc model_store.cc speeds_stage.cc stages.cc sections.cc process.cc validation.cc run.cc run_tables.cc run_threads.cc)
target_link_libraries(trackride_pipeline PUBLIC trackride_core trackride_ingest trackride_spectral trackride_inversion
                                                trackride_fit trackride_speeds trackride_vehicle_response
                                                trackride_reports
                                         PRIVATE Threads::Threads)
trackride_target_defaults(trackride_pipeline)
trackride_unity_build(trackride_pipeline)
trackride_sanitizer_o0(trackride_pipeline HOT vehicle_model.cc model_store.cc)
