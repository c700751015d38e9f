# Precompiled third-party headers for the targets with many small sources (the test
# executables and the Qt library): parsing gtest, Eigen and Qt's widget headers was most
# of each test file's compile time (a small core test: 7.8 s, 3.6 s with them precompiled).
# Only headers we do not edit go in, so a change to our own headers rebuilds nothing more.
# POSEMLS_PRECOMPILED_HEADERS=OFF builds without them (to check that each file includes
# what it uses).
option(POSEMLS_PRECOMPILED_HEADERS "Precompile third-party headers for tests and the UI" ON)

set(posemls_pch_standard <algorithm> <cmath> <cstdint> <filesystem> <fstream> <functional>
    <limits> <map> <memory> <optional> <sstream> <string> <vector>)
set(posemls_pch_engine <Eigen/Core> <Eigen/Geometry>)

# posemls_precompile_headers(TARGET [QT]): the standard library, Eigen and (tests) gtest;
# QT adds Qt's widget and test headers.
function(posemls_precompile_headers target)
  if(NOT POSEMLS_PRECOMPILED_HEADERS)
    return()
  endif()
  cmake_parse_arguments(PARSE_ARGV 1 pch "QT;GTEST" "" "")
  set(headers ${posemls_pch_standard} ${posemls_pch_engine})
  if(pch_GTEST)
    list(APPEND headers <gtest/gtest.h>)
  endif()
  if(pch_QT)
    list(APPEND headers <QtWidgets> <QtGui>)
    if(pch_GTEST)
      list(APPEND headers <QTest> <QSignalSpy>)
    endif()
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
  # With the standard headers precompiled, GCC 12 reports its false positives inside
  # std::string's operator+ (GCC bug 105651) as if in our code: -Warray-bounds and
  # -Wstringop-overflow at every '"'" + path + "'"'.
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds -Wno-stringop-overflow>)
endfunction()
