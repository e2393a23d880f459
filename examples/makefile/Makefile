# A firmware project of your own on an installed auvmpc, with plain GNU make (examples/README.md,
# "Without CMake"). The installed headers know the library's real type and sizes
# (auvmpc/build_config.h, included by every auvmpc header): no -D is needed, and a contradicting
# -DAUVMPC_USE_FLOAT or -DAUVMPC_N_MAX stops the compilation with an #error.
#
#   make -f examples/makefile/Makefile AUVMPC_PREFIX=/opt/auvmpc AUVMPC_REAL=float
#   ./auvmpc_make_example
#
# ctest example.makefile builds and runs it (in a directory of its own) against an installed
# float library; consumer.real_mismatch checks the #error.

AUVMPC_PREFIX ?= /opt/auvmpc
# The real type the library was built with (cmake -DAUVMPC_REAL=...): it names the archive.
AUVMPC_REAL ?= float
AUVMPC_LIBDIR ?= $(AUVMPC_PREFIX)/lib

# The directory of this Makefile, so that it can be used with -f from any build directory.
EXAMPLE_DIR := $(dir $(lastword $(MAKEFILE_LIST)))

# All auvmpc needs: its include directory, its archive and libm (CPPFLAGS, CFLAGS, LDFLAGS and
# LDLIBS stay yours, and may be given on the command line).
AUVMPC_INCLUDES = -I$(AUVMPC_PREFIX)/include
AUVMPC_LIBS = $(AUVMPC_LIBDIR)/libauvmpc_$(AUVMPC_REAL).a -lm

CFLAGS ?= -std=c99 -O2 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion

auvmpc_make_example: $(EXAMPLE_DIR)main.c $(AUVMPC_LIBDIR)/libauvmpc_$(AUVMPC_REAL).a
	$(CC) $(CPPFLAGS) $(AUVMPC_INCLUDES) $(CFLAGS) $(EXAMPLE_DIR)main.c -o $@ \
	    $(LDFLAGS) $(AUVMPC_LIBS) $(LDLIBS)

clean:
	rm -f auvmpc_make_example

.PHONY: clean
