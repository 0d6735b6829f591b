# One static library per module; dependencies point one way:
# core -> camera -> io -> (frontend -> baseline, filter, eval, report, sim) -> pipeline
#   -> config -> benchmark -> apps
add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(frontend)
add_subdirectory(baseline)
add_subdirectory(filter)
add_subdirectory(eval)
add_subdirectory(report)
add_subdirectory(pipeline)
add_subdirectory(sim)
add_subdirectory(viz)
add_subdirectory(config)
add_subdirectory(benchmark)
