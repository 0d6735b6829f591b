ekfslam_add_test(test_config SOURCES test_config.cpp test_presets.cpp DEPS ekfslam::config)
target_compile_definitions(test_config PRIVATE EKFSLAM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
