ekfslam_add_test(test_parser_corpus SOURCES test_parser_corpus.cpp DEPS ekfslam_parser_inputs)
target_compile_definitions(test_parser_corpus
  PRIVATE EKFSLAM_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/fuzz/corpus")
