# Warning flags for the project's own test, bench and tool targets (never forced on consumers).
function(sbmpo_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endfunction()
