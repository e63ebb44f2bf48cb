/* libreissner — umbrella header: includes the whole public API of the synthesis library
 * (libreissner).  The signal analysis (partial estimation) is a library of its own,
 * libreissner-analysis (pkg-config reissner-analysis): include "reissner/partials.h" for it. */
#ifndef REISSNER_H
#define REISSNER_H
#include "common.h"
#include "se3.h"
#include "beam.h"
#include "scene.h"
#include "modal.h"
#include "operators.h"
#include "jets.h"
#include "resonator.h"
#include "decimator.h"
#include "model.h"
#include "synth.h"
#include "transfer.h"
#include "reference.h"
#include "kernel.h"
#endif
