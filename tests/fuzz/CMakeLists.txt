# libFuzzer harnesses (CLEARRIG_FUZZ=ON, clang): docs/ci.md "Fuzzing"; run with deploy/run-fuzz.sh.
# Corpora in corpus/<harness>/, dictionaries <harness>.dict.
clearrig_add_fuzzer(fuzz_campaign LIBS clearance_campaign)
clearrig_add_fuzzer(fuzz_http_api LIBS clearrig_web clearrig_db nlohmann_json::nlohmann_json)
# query.cc compiled in: the parsing needs nothing else of the web library.
clearrig_add_fuzzer(fuzz_query SOURCES ${PROJECT_SOURCE_DIR}/web/query.cc LIBS nlohmann_json::nlohmann_json)
# convert.cc is compiled in (rather than linking clearrig_rig with its DDS nodes): the harness
# needs only the generated types, the conversion layer and the plant emulator.
clearrig_add_fuzzer(fuzz_dds_messages SOURCES ${PROJECT_SOURCE_DIR}/rig/convert.cc
                    LIBS clearrig_rig_sim clearrig_idl)
clearrig_add_fuzzer(fuzz_db_reader LIBS clearrig_web clearrig_db clearrig_compare nlohmann_json::nlohmann_json)
