# One static library per module; dependencies point one way:
# core -> camera -> io -> (frontend, filter, pipeline, sim, eval, viz) -> config -> apps
add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(frontend)
add_subdirectory(filter)
add_subdirectory(eval)
add_subdirectory(pipeline)
add_subdirectory(sim)
add_subdirectory(viz)
add_subdirectory(config)
