# Objective analysis (Eq. 5.5-5.19) and the SVP-variance objective.
add_library(areabench_oa STATIC src/oa.cpp src/svp_variance.cpp src/lookback_kernel.cpp src/dense_kernels.cpp src/banded_oa.cpp)
target_include_directories(areabench_oa PUBLIC include)
target_link_libraries(areabench_oa PUBLIC areabench_core)
areabench_warnings(areabench_oa)
