/* libreissner — umbrella header: includes the whole public API. */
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
#include "partials.h"
#include "kernel.h"
#endif
