# cmake -P check of a bad `simulate:` section: -DVACTS=... -DSTUDY=... -DOUT=... -DPATTERN=regex.
# `vacts simulate STUDY --out OUT` must exit with status 2 (bad input) and print PATTERN on stderr.
execute_process(COMMAND "${VACTS}" simulate "${STUDY}" --out "${OUT}" RESULT_VARIABLE _rc
                ERROR_VARIABLE _err OUTPUT_QUIET)
if(NOT _rc EQUAL 2)
  message(FATAL_ERROR "expected exit status 2, got ${_rc}; stderr: ${_err}")
endif()
if(NOT _err MATCHES "${PATTERN}")
  message(FATAL_ERROR "expected [${PATTERN}] on stderr, got [${_err}]")
endif()
