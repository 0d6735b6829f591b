# One static library per module; dependencies point one way:
add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(config)
