/* The SCAS law of docs/icd.md "SCAS implementation rules", rules L1-L9, for one frame. */
#ifndef CYCLONE_SCAS_LAW_H
#define CYCLONE_SCAS_LAW_H

#include <stdint.h>

#include "clearrig.h"

/* Deliberately broken variants (--variant), each differing from SCAS_REFERENCE in one respect. */
typedef enum {
  SCAS_REFERENCE = 0,          /* the rules as written */
  SCAS_NO_ANTIWINDUP,          /* L7 ignored: integrates while saturated */
  SCAS_INTEGRATOR_AFTER_UPDATE,/* L6 broken: command and .integrator use xi_{k+1} */
  SCAS_IGNORE_VALID_MASK,      /* L8 broken: valid_mask not looked at (non-finite still holds) */
  SCAS_WRONG_SIGN,             /* L3 broken: raw_j = u_cas - k_rate[j] q */
  SCAS_OWN_TABLES              /* L10: its own gain table, k_p 0.2 % above the configuration's */
} scas_variant;

/* Returns the variant named NAME, or -1. */
int scas_variant_from_name(const char *name);
const char *scas_variant_name(scas_variant v);

typedef struct {
  double xi;                            /* integrator state xi_k (rad s) */
  double u_prev[clearrig_idl_kMaxInputs]; /* previous answer's u_cmd of this run (L8) */
} scas_law_state;

/* L6: the state at the first frame of a run. */
void scas_law_reset(scas_law_state *s);

/* One law step (L1-L9): fills out->u_cmd, out->e_theta, out->integrator and out->num_inputs
   for frame F of configuration CFG with the pilot command P (the one F names), and advances S. */
void scas_law_step(scas_variant variant, const clearrig_idl_PlantConfig *cfg,
                   const clearrig_idl_SensorFrame *f, const clearrig_idl_PilotCommand *p,
                   scas_law_state *s, clearrig_idl_ActuatorFrame *out);

/* M3: checks CFG; returns NULL when it is acceptable, else the reason (static text). */
const char *scas_config_problem(const clearrig_idl_PlantConfig *cfg);

#endif
