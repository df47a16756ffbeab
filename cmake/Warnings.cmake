# areabench_warnings(target): -Wall -Wextra on our own code only (dependencies are SYSTEM includes).
function(areabench_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()
