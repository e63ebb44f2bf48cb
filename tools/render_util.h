/* What reissner-render and reissner-sweep share (tools/common_render.c): the sound format from
 * an output name, the force signal, the channel comment, the block loop and the run's warnings. */
#ifndef REISSNER_TOOLS_RENDER_UTIL_H
#define REISSNER_TOOLS_RENDER_UTIL_H
#include <stddef.h>
#include "reissner/reference.h"
#include "reissner/reissner.h"

/* The libsndfile major format from the extension of `path` (.wav .flac .aiff .aif) and the
 * subtype from `format` (float, pcm24, pcm16; FLAC without format_given takes pcm24).  `flag`
 * names the option the path came from in messages ("-o", "manifest row 3 output").  0, or -1
 * with a message in err (REISSNER_ERRLEN bytes). */
int rt_sound_format(const char *path, const char *flag, const char *format, int format_given,
                    int *major, int *subtype, char *err);

/* Read the first channel of a force file (its sample rate must be fs; `key` names where the path
 * came from, "--input" or "excite.file") into a malloc'd *out of *frames samples.  0, or -1 with
 * a message. */
int rt_read_force(const char *path, const char *key, double fs, double **out, long *frames,
                  char *err);

/* The whole force signal of a validated scene, total + 2 samples into force: a signal of
 * `frames` samples (times excite.amplitude, cut or padded with zeros) for kind = signal, else
 * the built-in strike. */
void rt_force(const reissner_scene *sc, const double *file, long frames, size_t total,
              double *force);

/* What each channel holds, "reissner channels: NAME [UNIT]; ..." (NAME[k] for order k with
 * per_order, "normalised" units with normalize), for the sound file's comment: reissner-analyze
 * names its pictures from it. */
void rt_channel_comment(const reissner_scene *sc, int per_order, int normalize, char *com,
                        size_t n);

/* Render `total` samples of force through the synth (or the reference, when ref is not NULL;
 * per_order: reissner_synth_process_orders) in blocks of 256 into data (total x nch
 * interleaved).  *first_fault receives the sample position of the first faulty block (or the
 * non-finite input sample), -1 if none; returns 1 if a block faulted, else 0.  `prog` prefixes
 * the reference's warning; a progress bar is drawn on a terminal when progress is set. */
int rt_process(reissner_synth *syn, reissner_reference *ref, int per_order, const double *force,
               size_t total, int nch, double *data, double *first_fault, int progress,
               const char *prog);

/* The run's warnings on stderr, each line prefixed by `prog` (the domain, renormalisation clamps,
 * the feeding set, the rigid spin, the faults with the time of the first). */
void rt_warn_status(const reissner_synth *syn, const reissner_scene *sc, double first_fault,
                    const char *prog);
#endif
