/* The SCAS law, docs/icd.md "SCAS implementation rules" L1-L9 (and the M3 configuration check).
   All arithmetic in binary64 in the order the rules write it; built with -ffp-contract=off. */
#include "scas_law.h"

#include <math.h>
#include <string.h>

static const char *const kVariantNames[] = {
  "reference", "no-antiwindup", "integrator-after-update", "ignore-valid-mask", "wrong-sign", "own-tables",
};

int scas_variant_from_name(const char *name) {
  for (int i = 0; i < (int)(sizeof kVariantNames / sizeof kVariantNames[0]); ++i)
    if (strcmp(name, kVariantNames[i]) == 0) return i;
  return -1;
}

const char *scas_variant_name(scas_variant v) { return kVariantNames[v]; }

static double clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

void scas_law_reset(scas_law_state *s) {
  s->xi = 0.0;
  for (int i = 0; i < clearrig_idl_kMaxInputs; ++i) s->u_prev[i] = 0.0;
}

/* L6 integrator update, with L7 unless the variant ignores it. */
static double next_integrator(scas_variant variant, const clearrig_idl_PlantConfig *cfg,
                              double xi, double e, double dt, int saturated_push) {
  if (saturated_push && variant != SCAS_NO_ANTIWINDUP) return xi;  /* L7 */
  double v = xi + e * dt;
  double lim = cfg->integrator_limit;
  if (lim > 0.0) v = clamp(v, -lim, lim);  /* <= 0: no limit */
  return v;
}

void scas_law_step(scas_variant variant, const clearrig_idl_PlantConfig *cfg,
                   const clearrig_idl_SensorFrame *f, const clearrig_idl_PilotCommand *p,
                   scas_law_state *s, clearrig_idl_ActuatorFrame *out) {
  const uint32_t m = cfg->num_inputs;
  const double theta = f->y[cfg->theta_output];            /* L1 */
  const double q = f->y[cfg->q_output];
  const double theta_cmd = p->theta_cmd_rad;
  const double throttle = p->throttle_pct;
  const int has_throttle = cfg->throttle_input >= 0;
  out->num_inputs = m;

  /* L8: invalid inputs hold the previous answer. */
  int invalid = 0;
  if (variant != SCAS_IGNORE_VALID_MASK) {
    if (!((f->valid_mask >> cfg->theta_output) & 1u) || !((f->valid_mask >> cfg->q_output) & 1u))
      invalid = 1;
  }
  if (!isfinite(theta) || !isfinite(q) || !isfinite(theta_cmd) ||
      (has_throttle && !isfinite(throttle)))
    invalid = 1;
  if (invalid) {
    for (int i = 0; i < clearrig_idl_kMaxInputs; ++i) out->u_cmd[i] = s->u_prev[i];
    out->e_theta = 0.0;                                     /* L9 */
    out->integrator = s->xi;
    return;
  }

  /* L2 */
  const double rate = cfg->plant_rate_hz / (double)cfg->frame_divider;
  const double dt = 1.0 / rate;
  /* L3 */
  const double k_p = variant == SCAS_OWN_TABLES ? cfg->gains[0] * 1.002 : cfg->gains[0];
  const double k_i = cfg->gains[1];
  const double e = theta_cmd - theta;
  const double push = k_i * e;                              /* L7 */

  double u[clearrig_idl_kMaxInputs];
  for (int i = 0; i < clearrig_idl_kMaxInputs; ++i) u[i] = 0.0;
  for (uint32_t i = 0; i < m; ++i)                          /* L5 (overwritten below) */
    u[i] = clamp(0.0, cfg->scas_out_min[i], cfg->scas_out_max[i]);
  if (has_throttle) {                                       /* L4 */
    const uint32_t t = (uint32_t)cfg->throttle_input;
    u[t] = clamp(throttle, cfg->scas_out_min[t], cfg->scas_out_max[t]);
  }

  const double xi_k = s->xi;
  int saturated_push = 0;
  double u_cas = (k_p * e) + (k_i * xi_k);
  for (uint32_t j = 0; j < cfg->num_effectors; ++j) {
    const uint32_t i = cfg->effector_inputs[j];
    const double k_rate = cfg->gains[2 + j];
    const double raw = variant == SCAS_WRONG_SIGN ? u_cas - k_rate * q : u_cas + k_rate * q;
    if ((raw > cfg->scas_out_max[i] && push > 0.0) || (raw < cfg->scas_out_min[i] && push < 0.0))
      saturated_push = 1;
    u[i] = clamp(raw, cfg->scas_out_min[i], cfg->scas_out_max[i]);
  }
  const double xi_next = next_integrator(variant, cfg, xi_k, e, dt, saturated_push);

  double xi_out = xi_k;                                     /* L6: the value before the update */
  if (variant == SCAS_INTEGRATOR_AFTER_UPDATE) {
    /* Broken: the command and the recorded integrator use xi_{k+1} (L7's decision as above). */
    xi_out = xi_next;
    u_cas = (k_p * e) + (k_i * xi_next);
    for (uint32_t j = 0; j < cfg->num_effectors; ++j) {
      const uint32_t i = cfg->effector_inputs[j];
      const double raw = u_cas + cfg->gains[2 + j] * q;
      u[i] = clamp(raw, cfg->scas_out_min[i], cfg->scas_out_max[i]);
    }
  }

  for (int i = 0; i < clearrig_idl_kMaxInputs; ++i) {
    out->u_cmd[i] = u[i];
    s->u_prev[i] = u[i];
  }
  out->e_theta = e;                                         /* L9 */
  out->integrator = xi_out;
  s->xi = xi_next;
}

const char *scas_config_problem(const clearrig_idl_PlantConfig *c) {
  if (c->num_states > clearrig_idl_kMaxStates) return "num_states > 16";
  if (c->num_inputs > clearrig_idl_kMaxInputs) return "num_inputs > 8";
  if (c->num_outputs > clearrig_idl_kMaxOutputs) return "num_outputs > 16";
  if (c->num_params > clearrig_idl_kMaxParams) return "num_params > 16";
  if (c->num_faults > clearrig_idl_kMaxFaults) return "num_faults > 8";
  if (c->num_gains > clearrig_idl_kMaxGains) return "num_gains > 8";
  if (c->num_effectors < 1 || c->num_effectors > 4) return "num_effectors not in 1..4";
  if (c->theta_output >= c->num_outputs) return "theta_output >= num_outputs";
  if (c->q_output >= c->num_outputs) return "q_output >= num_outputs";
  for (uint32_t j = 0; j < c->num_effectors; ++j)
    if (c->effector_inputs[j] >= c->num_inputs) return "effector input >= num_inputs";
  if (c->throttle_input >= 0 && (uint32_t)c->throttle_input >= c->num_inputs)
    return "throttle_input >= num_inputs";
  if (!(c->plant_rate_hz > 0.0) || !isfinite(c->plant_rate_hz)) return "plant_rate_hz not > 0";
  if (c->frame_divider < 1) return "frame_divider < 1";
  if (c->mode != clearrig_idl_STEP_LOCKSTEP && c->mode != clearrig_idl_STEP_REALTIME)
    return "unknown step mode";
  if (c->law_kind != 0) return "law_kind not 0";
  if (c->num_gains < 2 + c->num_effectors) return "num_gains < 2 + num_effectors";
  /* Beyond M3 (L9: every double of an answer finite): the law's own numbers must be finite. */
  for (uint32_t g = 0; g < 2 + c->num_effectors; ++g)
    if (!isfinite(c->gains[g])) return "gain not finite";
  for (uint32_t i = 0; i < c->num_inputs; ++i)
    if (!isfinite(c->scas_out_min[i]) || !isfinite(c->scas_out_max[i]))
      return "scas_out limit not finite";
  if (!isfinite(c->integrator_limit)) return "integrator_limit not finite";
  return NULL;
}
