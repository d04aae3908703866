# Every subcommand answers --help with status 0; an unknown one is a usage error (status 2).
add_test(NAME cli.help COMMAND vacts --help)
add_test(NAME cli.version COMMAND vacts --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "vacts [0-9]+\\.[0-9]+")
foreach(sub analyze check sweep merge optimize simulate)
  add_test(NAME cli.help.${sub} COMMAND vacts ${sub} --help)
endforeach()
add_test(NAME cli.unknown_subcommand COMMAND vacts frobnicate)
set_tests_properties(cli.unknown_subcommand PROPERTIES WILL_FAIL TRUE)
