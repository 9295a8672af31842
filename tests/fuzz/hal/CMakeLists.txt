# fuzz_candump: libFuzzer over the candump -L line parser (hal/can/candump_log.hpp). Seeds in
# corpus/ are lines this repository's log writer produces (by hand: fuzz_candump
# -max_total_time=60 corpus/). The CAN sources are compiled here, with the fuzzer's coverage
# flags, rather than linking cgrasp_hal, whose camera backends pull PCL.
add_library(cgrasp_fuzz_can STATIC ${PROJECT_SOURCE_DIR}/hal/src/can/candump_log.cpp
            ${PROJECT_SOURCE_DIR}/lib/src/status.cpp)
target_include_directories(cgrasp_fuzz_can PUBLIC ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_SOURCE_DIR}/hal/include)
target_compile_features(cgrasp_fuzz_can PUBLIC cxx_std_20)

cgrasp_add_fuzzer(candump SOURCES fuzz_candump.cpp LIBS cgrasp_fuzz_can)
