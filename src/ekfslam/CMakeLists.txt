# One static library per module; dependencies point one way:
# core -> camera -> io -> (frontend, filter, eval) -> pipeline -> config -> api   (the core)
# then the components: baseline (-> methods), sim, loop (Ceres), and report, viz, methods, benchmark
# (the modules of the command line), each above the core. The baselines' and loop closure's
# configurations (baseline_config, loop_config: plain data, header-only, above frontend and
# below pipeline) are part of the core, built whether their components are or not.
add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(frontend)
add_subdirectory(baseline)
add_subdirectory(loop)  # loop_config always; the loop component with EKFSLAM_BUILD_LOOP
add_subdirectory(filter)
add_subdirectory(eval)
add_subdirectory(pipeline)
add_subdirectory(config)
add_subdirectory(api)
if(EKFSLAM_BUILD_SIM)
  add_subdirectory(sim)
endif()
if(EKFSLAM_BUILD_APPS)
  add_subdirectory(report)
  add_subdirectory(viz)
  add_subdirectory(methods)
  add_subdirectory(benchmark)
endif()
