// <gtest/gtest.h> includes <unistd.h>, whose POSIX function pipe() cannot coexist with namespace
// pipe in one translation unit. Include this first in a test instead of <gtest/gtest.h>: it
// renames the POSIX declaration for that translation unit only.
#pragma once

#define pipe posix_pipe
#include <gtest/gtest.h>
#undef pipe
