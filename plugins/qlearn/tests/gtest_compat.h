// <gtest/gtest.h> includes <unistd.h>, whose POSIX function pipe() clashes with namespace pipe.
// Include this header first in a test instead of <gtest/gtest.h>: it renames the POSIX
// declaration for this translation unit only.
#pragma once

#define pipe posix_pipe
#include <gtest/gtest.h>
#undef pipe
