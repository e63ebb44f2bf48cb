/* libreissner — beam parameters: validation and derived quantities (MATH §2). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "internal.h"
#include "reissner/beam.h"

void reissner_beam_params_default(reissner_beam_params *p)
{
    memset(p, 0, sizeof *p);
    p->length = 0.65;
    p->radius = 0.5e-3;
    p->density = 7850.0;
    p->young = 2e11;
    p->shear = 8e10;
    p->poisson = 0.0;
    p->shear_coef = 1.0;
    p->tension = 70.0;
    p->yield = 2.0e9;
    p->twist = REISSNER_TWIST_FREE;
    /* T60 6 s at 82 Hz and 1 s at 2 kHz (the steel-e2 preset). */
    reissner_loss_from_t60(6.0, 82.0, 1.0, 2000.0, &p->sigma0, &p->sigma1, NULL);
}

reissner_status reissner_loss_from_t60(double t60_low, double f_low, double t60_high,
                                       double f_high, double *sigma0, double *sigma1, char *err)
{
    reissner_status st;
    if ((st = rs_check_range(err, "loss.t60_low", t60_low, 1e-6, 1e9))) return st;
    if ((st = rs_check_range(err, "loss.t60_high", t60_high, 1e-6, 1e9))) return st;
    if ((st = rs_check_range(err, "loss.f_low", f_low, 1e-3, 1e7))) return st;
    if ((st = rs_check_range(err, "loss.f_high", f_high, 1e-3, 1e7))) return st;
    if (!(f_high > f_low))
        return rs_error(err, REISSNER_EINVAL,
                        "loss.f_high = %g Hz must be greater than loss.f_low = %g Hz", f_high,
                        f_low);
    double sl = 3.0 * RS_LN10 / t60_low, sh = 3.0 * RS_LN10 / t60_high;
    double wl = 2.0 * RS_PI * f_low, wh = 2.0 * RS_PI * f_high;
    /* σ = σ0 + σ1 ω² through both points */
    double s1 = (sh - sl) / (wh * wh - wl * wl);
    double s0 = sl - s1 * wl * wl;
    if (s1 < 0)
        return rs_error(err, REISSNER_EINVAL,
                        "loss.t60_high = %g s at %g Hz is longer than loss.t60_low = %g s at %g "
                        "Hz: sigma1 would be negative (accepted: t60_high <= t60_low)",
                        t60_high, f_high, t60_low, f_low);
    if (s0 < 0) {
        double tmax = 3.0 * RS_LN10 / (sh * wl * wl / (wh * wh));
        return rs_error(err, REISSNER_EINVAL,
                        "loss.t60_low = %g s at %g Hz needs sigma0 < 0 given t60_high = %g s at %g "
                        "Hz (accepted: t60_low <= %g s)",
                        t60_low, f_low, t60_high, f_high, tmax);
    }
    if (sigma0) *sigma0 = s0;
    if (sigma1) *sigma1 = s1;
    return REISSNER_OK;
}

reissner_status reissner_beam_init(reissner_beam *b, const reissner_beam_params *p, char *err)
{
    reissner_status st;
    if (!b || !p) return rs_error(err, REISSNER_EINVAL, "beam: NULL argument");
    memset(b, 0, sizeof *b);
    if ((st = rs_check_range(err, "string.length", p->length, REISSNER_LENGTH_MIN,
                             REISSNER_LENGTH_MAX)))
        return st;
    if ((st = rs_check_range(err, "string.density", p->density, REISSNER_DENSITY_MIN,
                             REISSNER_DENSITY_MAX)))
        return st;
    if ((st = rs_check_range(err, "string.young", p->young, REISSNER_MODULUS_MIN,
                             REISSNER_MODULUS_MAX)))
        return st;
    double A, Ia, Ip;
    if (p->radius != 0.0) {
        if ((st = rs_check_range(err, "string.radius", p->radius, REISSNER_RADIUS_MIN,
                                 REISSNER_RADIUS_MAX)))
            return st;
        double r2 = p->radius * p->radius;
        A = RS_PI * r2;
        Ia = RS_PI * r2 * r2 / 4.0;
        Ip = 2.0 * Ia;
    } else {
        double amin = RS_PI * REISSNER_RADIUS_MIN * REISSNER_RADIUS_MIN;
        double amax = RS_PI * REISSNER_RADIUS_MAX * REISSNER_RADIUS_MAX;
        if ((st = rs_check_range(err, "string.area", p->area, amin, amax))) return st;
        if ((st = rs_check_range(err, "string.inertia", p->inertia, 1e-30, 1.0))) return st;
        if ((st = rs_check_range(err, "string.polar", p->polar, 1e-30, 1.0))) return st;
        /* For any section, Ia <= A²/(4π)·(something); the polar moment obeys Ip = I2 + I3. */
        A = p->area;
        Ia = p->inertia;
        Ip = p->polar;
    }
    double G;
    if (p->shear != 0.0) {
        if ((st = rs_check_range(err, "string.shear", p->shear, REISSNER_MODULUS_MIN,
                                 REISSNER_MODULUS_MAX)))
            return st;
        G = p->shear;
    } else {
        if (!(p->poisson > -1.0 && p->poisson <= 0.5))
            return rs_error(err, REISSNER_EINVAL,
                            "string.poisson = %g is out of range (accepted: -1 < poisson <= 0.5)",
                            p->poisson);
        G = p->young / (2.0 * (1.0 + p->poisson));
    }
    if ((st = rs_check_range(err, "string.shear_coef", p->shear_coef, 0.1, 1.0))) return st;
    if (!(p->yield == 0.0 || (p->yield > 0 && isfinite(p->yield))))
        return rs_error(err, REISSNER_EINVAL,
                        "string.yield = %g is out of range (accepted: 0 = unchecked, or > 0 Pa)",
                        p->yield);
    double EA = p->young * A;
    double tmax = REISSNER_MAX_PRESTRAIN * EA;
    if (p->yield > 0 && p->yield * A < tmax) tmax = p->yield * A;
    if (!(p->tension >= 0.0 && p->tension <= tmax)) {
        if (!(p->tension >= 0.0))
            return rs_error(err, REISSNER_EINVAL,
                            "string.tension = %g N is out of range (accepted: 0 to %g N)",
                            p->tension, tmax);
        /* the tension conflicts with the section (and the yield stress or Young's modulus):
         * name every key of the conflict and what each would accept, since the user may just
         * have set any of them (a thinner radius makes the preset's tension too high) */
        char sec[96];
        double need_a; /* the area the tension needs */
        const int by_yield = p->yield > 0 && p->yield * A <= REISSNER_MAX_PRESTRAIN * EA;
        need_a = by_yield ? p->tension / p->yield : p->tension / (REISSNER_MAX_PRESTRAIN * p->young);
        if (p->radius > 0)
            snprintf(sec, sizeof sec, "string.radius = %g m, or string.radius >= %.3g m", p->radius,
                     sqrt(need_a / RS_PI));
        else
            snprintf(sec, sizeof sec, "string.area = %g m^2, or string.area >= %.3g m^2", p->area,
                     need_a);
        if (by_yield)
            return rs_error(err, REISSNER_EINVAL,
                            "string.tension = %g N exceeds the yield stress times the area of the "
                            "section (string.yield = %g Pa, %s): accepted: string.tension <= %g N "
                            "at %s, or string.yield >= %.3g Pa (0 = unchecked)",
                            p->tension, p->yield, p->radius > 0 ? "from string.radius" : "string.area",
                            tmax, sec, p->tension / A);
        return rs_error(err, REISSNER_EINVAL,
                        "string.tension = %g N exceeds a pre-strain of %g (string.young = %g Pa "
                        "times the area of the section, %s): accepted: string.tension <= %g N at "
                        "%s, or string.young >= %.3g Pa",
                        p->tension, REISSNER_MAX_PRESTRAIN, p->young,
                        p->radius > 0 ? "from string.radius" : "string.area", tmax, sec,
                        p->tension / (REISSNER_MAX_PRESTRAIN * A));
    }
    if ((st = rs_check_range(err, "loss.sigma0", p->sigma0, 0.0, 1e9))) return st;
    if ((st = rs_check_range(err, "loss.sigma1", p->sigma1, 0.0, 1.0))) return st;
    if (p->twist != REISSNER_TWIST_FIXED && p->twist != REISSNER_TWIST_FREE)
        return rs_error(err, REISSNER_EINVAL, "string.twist = %d is not fixed or free",
                        (int)p->twist);

    b->p = *p;
    b->rho = p->density;
    b->E = p->young;
    b->G = G;
    b->A = A;
    b->Ia = Ia;
    b->Ip = Ip;
    b->N0 = p->tension;
    b->lambda = 1.0 + p->tension / EA;
    b->ell = p->length;
    b->L = p->length / b->lambda;
    double GAs = p->shear_coef * G * A;
    b->kappa = b->lambda * GAs - b->N0;
    if (!(b->kappa > 0))
        return rs_error(err, REISSNER_EINVAL,
                        "string.tension = %g N exceeds lambda*G*A = %g N: the straight state is "
                        "unstable in shear",
                        p->tension, b->lambda * GAs);
    b->J[0] = b->rho * Ip;
    b->J[1] = b->rho * Ia;
    b->J[2] = b->rho * Ia;
    b->J[3] = b->J[4] = b->J[5] = b->rho * A;
    b->Sigma[0] = G * Ip;
    b->Sigma[1] = b->Sigma[2] = b->E * Ia;
    b->Sigma[3] = EA;
    b->Sigma[4] = b->Sigma[5] = GAs;
    b->sigma0 = p->sigma0;
    b->sigma1 = p->sigma1;
    b->twist = p->twist;
    return REISSNER_OK;
}
