# busca_man.cmake - writes the busca(1) man page from the command's own
# --help texts (busca --help, then busca COMMAND --help for each command),
# so the page never drifts from the program. Run at build time:
#   cmake -DBUSCA=path/to/busca -DOUT=busca.1 -DVERSION=0.1.0 -P busca_man.cmake
if(NOT BUSCA OR NOT OUT)
  message(FATAL_ERROR "busca_man.cmake: give -DBUSCA=... and -DOUT=...")
endif()

# Text as roff: backslashes doubled, a leading '.' or '\'' guarded, '-' as \-.
function(busca_roff text out_var)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "-" "\\-" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()

execute_process(COMMAND ${BUSCA} --help OUTPUT_VARIABLE main_help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "busca_man.cmake: '${BUSCA} --help' failed (${rc})")
endif()
# the commands: the lines "  NAME  text" under "commands:"
string(REGEX MATCH "commands:\n(([ ][ ][a-z]+[^\n]*\n)+)" _ "${main_help}")
string(REGEX MATCHALL "\n  [a-z]+" cmds "\n${CMAKE_MATCH_1}")
string(TIMESTAMP today "%Y-%m-%d" UTC) # SOURCE_DATE_EPOCH, when set, fixes it

set(page ".\\\" busca(1), generated from busca --help by cmake/busca_man.cmake: do not edit\n")
string(APPEND page ".TH BUSCA 1 \"${today}\" \"busca ${VERSION}\" \"User Commands\"\n")
string(APPEND page ".SH NAME\nbusca \\- the Dailisan & Lim bus\\-car cellular automaton, and its SUMO coupling\n")
string(APPEND page ".SH SYNOPSIS\n.B busca\n.I COMMAND\n[\\fIOPTIONS\\fR]\n.br\n.B busca\n.I COMMAND\n.B \\-\\-help\n")
string(APPEND page ".SH DESCRIPTION\n")
busca_roff("${main_help}" text)
string(APPEND page ".nf\n${text}.fi\n")
foreach(c IN LISTS cmds)
  string(STRIP "${c}" c)
  execute_process(COMMAND ${BUSCA} ${c} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc
                  ERROR_QUIET)
  if(NOT rc EQUAL 0)
    continue() # a command not built in (sumo without SUMO)
  endif()
  string(TOUPPER "${c}" upper)
  busca_roff("${help}" text)
  string(APPEND page ".SH BUSCA ${upper}\n.nf\n${text}.fi\n")
endforeach()
string(APPEND page ".SH FILES\n.TP\n.I share/doc/busca/README.md\nthe full manual: model, commands, outputs, SUMO coupling, reproduction of the paper\n")
string(APPEND page ".SH SEE ALSO\n.BR sumo (1),\n.BR netconvert (1)\n")
file(WRITE "${OUT}" "${page}")
