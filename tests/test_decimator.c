/* Tests of the linear-phase decimator (decimator.h, D10), against closed-form truths: the
 * frequency response computed from the taps by direct summation, symmetry (linear phase), the
 * reported delay on an impulse and on a band-limited sinusoid, and M = 1 identity. */
#include <string.h>
#include "testutil.h"
#include "reissner/decimator.h"

#define PI 3.14159265358979323846

static double response_db(const double *h, int L, double f, double fs)
{
    double re = 0, im = 0;
    for (int k = 0; k < L; k++) re += h[k] * cos(2 * PI * f * k / fs), im -= h[k] * sin(2 * PI * f * k / fs);
    return 10 * log10(re * re + im * im);
}

/* Passband [0, 20 kHz] flat to 2·8.686·10^(−A/20) dB and stopband (≥ 28 kHz at 48 kHz out) ≥ A − 3 dB (Kaiser's
 * formulas are approximate by a few dB), for M = 2, 3, 4 and A = 100, 120. */
START_TEST(decimator_response)
{
    int Ms[3] = {2, 3, 4};
    double As[2] = {100, 120};
    for (int a = 0; a < 2; a++)
        for (int i = 0; i < 3; i++) {
            reissner_decimator *d;
            char err[REISSNER_ERRLEN];
            ck_assert_msg(reissner_decimator_create(Ms[i], 2, 48000, 20000, As[a], &d, err) == 0, "%s", err);
            const double *h = reissner_decimator_taps(d);
            int L = reissner_decimator_length(d);
            double fs = 48000.0 * Ms[i];
            for (int k = 0; k < L; k++) ck_assert_close(h[k], h[L - 1 - k], 0); /* linear phase */
            double pmax = 0, smax = -1000;
            for (double f = 0; f <= 20000; f += 50) pmax = fmax(pmax, fabs(response_db(h, L, f, fs)));
            for (double f = 28000; f <= fs / 2; f += 37) smax = fmax(smax, response_db(h, L, f, fs));
            /* Kaiser: ripple δ ≈ 10^(−A/20) on both bands, 8.686 δ dB in the passband; ×2 margin */
            double tol = 2 * 8.686 * pow(10, -As[a] / 20);
            ck_assert_msg(pmax < tol, "M=%d A=%g: passband ripple %.3g dB > %.3g", Ms[i], As[a],
                          pmax, tol);
            ck_assert_msg(smax < -As[a] + 3, "M=%d A=%g: stopband %.1f dB", Ms[i], As[a], smax);
            ck_assert_int_eq((L - 1) / 2, reissner_decimator_delay(d) * Ms[i]);
            reissner_decimator_free(d);
        }
}
END_TEST

/* A 1 kHz sinusoid at 144 kHz, decimated by 3, equals the same sinusoid at 48 kHz delayed by the
 * reported number of output samples, to the passband ripple (1e-5 relative). */
START_TEST(decimator_delay_sinusoid)
{
    reissner_decimator *d;
    ck_assert_int_eq(reissner_decimator_create(3, 1, 48000, 20000, 120, &d, NULL), 0);
    int D = reissner_decimator_delay(d), got = 0;
    double errmax = 0;
    for (int n = 0; n < 3 * 4000; n++) {
        double x = sin(2 * PI * 1000.0 * n / 144000.0), y;
        if (reissner_decimator_push(d, &x, &y)) {
            int i = got++;
            if (i > 2 * D + 10)
                errmax = fmax(errmax, fabs(y - sin(2 * PI * 1000.0 * (i - D) / 48000.0)));
        }
    }
    ck_assert_int_eq(got, 4000);
    ck_assert_msg(errmax < 1e-5, "delayed sinusoid error %.3g", errmax);
    /* reset restarts the grid: an impulse at index 0 comes out as the taps at multiples of M */
    reissner_decimator_reset(d);
    const double *h = reissner_decimator_taps(d);
    for (int n = 0, i = 0; n < reissner_decimator_length(d); n++) {
        double x = n == 0 ? 1.0 : 0.0, y;
        if (reissner_decimator_push(d, &x, &y)) ck_assert_close(y, h[3 * i++], 1e-17);
    }
    reissner_decimator_free(d);
}
END_TEST

START_TEST(decimator_identity_and_errors)
{
    reissner_decimator *d;
    ck_assert_int_eq(reissner_decimator_create(1, 3, 48000, 20000, 120, &d, NULL), 0);
    ck_assert_int_eq(reissner_decimator_delay(d), 0);
    double x[3] = {1, -2, 3}, y[3];
    ck_assert_int_eq(reissner_decimator_push(d, x, y), 1);
    for (int c = 0; c < 3; c++) ck_assert_close(y[c], x[c], 0);
    reissner_decimator_free(d);
    char err[REISSNER_ERRLEN] = "";
    ck_assert_int_eq(reissner_decimator_create(0, 1, 48000, 20000, 120, &d, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "oversample"));
    ck_assert_int_eq(reissner_decimator_create(2, 1, 48000, 30000, 120, &d, err), REISSNER_EINVAL);
    ck_assert_ptr_nonnull(strstr(err, "passband"));
}
END_TEST

Suite *decimator_suite(void)
{
    Suite *s = suite_create("decimator");
    TCase *tc = tcase_create("fir");
    tcase_add_test(tc, decimator_response);
    tcase_add_test(tc, decimator_delay_sinusoid);
    tcase_add_test(tc, decimator_identity_and_errors);
    suite_add_tcase(s, tc);
    return s;
}
