# The README's C++ example is tests/example_readme.cpp (without its first comment line), so that
# the program the tests build is the one users read. -DREADME=README.md -DEXAMPLE=example.cpp
file(READ "${README}" readme)
file(READ "${EXAMPLE}" example)
string(REGEX REPLACE "^//[^\n]*\n" "" example "${example}")
string(FIND "${readme}" "```cpp\n${example}```" at)
if(at LESS 0)
  message(FATAL_ERROR "README.md's ```cpp block is not ${EXAMPLE}: copy the file into it")
endif()
message(STATUS "ok: README.md shows ${EXAMPLE}")
