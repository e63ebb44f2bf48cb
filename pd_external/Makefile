# reissner~ — the Pure Data external, built with pd-lib-builder against the static libreissner.
#   make -C pd_external LIBREISSNER=/abs/path/libreissner.a      (the top-level `make pd` does it)
lib.name = reissner

class.sources = reissner~.c
reissner~.class.sources = reissner_msg.c

LIBREISSNER ?= ../build/lib/libreissner.a
REISSNER_INCLUDE ?= ../libreissner/include

# no -ffast-math (pd-lib-builder's default): the messages' range checks must see NaN and inf
CFLAGS = -O2 -g -Wall -Wextra -Wshadow
cflags = -std=c11 -I$(REISSNER_INCLUDE) -Wall -Wextra -Werror -Wno-unused-parameter -Wno-cast-function-type
ldlibs = $(LIBREISSNER) $(shell pkg-config --libs gsl fftw3 inih 2>/dev/null) -lm -lpthread

datafiles = reissner~-help.pd reissner-meta.pd reissner-voice.pd reissner-voice.ini

PDLIBBUILDER_DIR ?= /usr/share/pd-lib-builder
include $(PDLIBBUILDER_DIR)/Makefile.pdlibbuilder

# relink when the library changes
reissner~.$(extension): $(LIBREISSNER)
