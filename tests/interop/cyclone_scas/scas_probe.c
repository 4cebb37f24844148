/* scas_probe: drives a SCAS on a domain through the cases the rig's campaigns do not reach
   (Cyclone to Cyclone, or against rig-scas): a refused configuration (M3, fault_code 3), a
   frame whose pilot command never comes (A2, fault_code 5), CMD_ABORT from FAULT (M6), frames
   of another run (A1), a short run to its end (M5) and CMD_SHUTDOWN (M8).
   Usage: scas_probe [--domain N] [--config FILE]; exit 0 when every check passed. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "clearrig.h"

static int g_failures = 0;
static dds_entity_t pp, w_cfg, w_ctl, w_sen, w_pil, r_act, r_sta;
static uint64_t g_seq = 0;

static int64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * INT64_C(1000000000) + ts.tv_nsec;
}

static void check(int ok, const char *what) {
  printf("%s  %s\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++g_failures;
}

static dds_qos_t *qos(int tl, int32_t depth) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, tl ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  const dds_data_representation_id_t x1[1] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, x1);
  return q;
}

/* Waits up to TIMEOUT_MS for a SCAS status with STATE (and run_id RUN unless 0, message
   prefix MSG unless NULL); returns it in *OUT. */
static int wait_status(uint32_t state, uint64_t run, const char *msg, int timeout_ms,
                       clearrig_idl_NodeStatus *out) {
  int64_t end = now_ns() + (int64_t)timeout_ms * 1000000;
  clearrig_idl_NodeStatus s;
  void *p = &s;
  dds_sample_info_t info;
  while (now_ns() < end) {
    while (dds_take(r_sta, &p, &info, 1, 1) > 0) {
      if (!info.valid_data || s.kind != clearrig_idl_NODE_KIND_SCAS) continue;
      if (getenv("PROBE_VERBOSE"))
        printf("      status %u run %" PRIu64 " step %" PRIu64 " fault %u \"%s\"\n", s.state, s.run_id,
               s.step, s.fault_code, s.message);
      if (s.state == state && (run == 0 || s.run_id == run) &&
          (msg == NULL || strncmp(s.message, msg, strlen(msg)) == 0)) {
        if (out) *out = s;
        return 1;
      }
    }
    dds_sleepfor(DDS_MSECS(5));
  }
  return 0;
}

static int count_answers(int wait_ms, uint64_t run, uint64_t *last_step) {
  int n = 0;
  int64_t end = now_ns() + (int64_t)wait_ms * 1000000;
  clearrig_idl_ActuatorFrame a;
  void *p = &a;
  dds_sample_info_t info;
  while (now_ns() < end) {
    while (dds_take(r_act, &p, &info, 1, 1) > 0)
      if (info.valid_data && a.run_id == run) {
        ++n;
        if (last_step) *last_step = a.step;
      }
    dds_sleepfor(DDS_MSECS(5));
  }
  return n;
}

static void command(uint32_t cmd, uint64_t run) {
  clearrig_idl_RunControl c = {run, (uint64_t)now_ns(), ++g_seq, cmd};
  dds_write(w_ctl, &c);
}

static clearrig_idl_PlantConfig make_config(uint64_t run) {
  static clearrig_idl_PlantConfig c;
  memset(&c, 0, sizeof c);
  c.run_id = run;
  strcpy(c.model_name, "probe");
  c.num_states = 2;
  c.num_inputs = 2;
  c.num_outputs = 2;
  c.mode = clearrig_idl_STEP_LOCKSTEP;
  c.plant_rate_hz = 100.0;
  c.frame_divider = 1;
  c.num_steps = 10;
  c.law_kind = 0;
  c.num_gains = 3;
  c.gains[0] = 10.0;
  c.gains[1] = 1.0;
  c.gains[2] = 2.0;
  c.num_effectors = 1;
  c.effector_inputs[0] = 0;
  c.throttle_input = 1;
  c.scas_out_min[0] = c.scas_out_min[1] = -100.0;
  c.scas_out_max[0] = c.scas_out_max[1] = 100.0;
  c.theta_output = 0;
  c.q_output = 1;
  c.actuator_min[0] = c.actuator_min[1] = -100.0;  /* rig-scas checks the plant's fields too */
  c.actuator_max[0] = c.actuator_max[1] = 100.0;
  c.tilt_deg = 0.0;
  c.man_duration_s = 1.0;
  strcpy(c.state_names[0], "theta"); strcpy(c.state_names[1], "q");  /* rig-scas needs names */
  strcpy(c.output_names[0], "theta"); strcpy(c.output_names[1], "q");
  strcpy(c.input_names[0], "d_elv"); strcpy(c.input_names[1], "d_th");  /* rig-scas: "manoeuvre: start_s >= 0, duration_s > 0" even with none */
  return c;
}

static void frame(uint64_t run, uint64_t step, uint64_t pilot_step) {
  clearrig_idl_SensorFrame f;
  memset(&f, 0, sizeof f);
  f.run_id = run;
  f.step = step;
  f.timestamp_ns = (uint64_t)now_ns();
  f.timestamp_sample_ns = step * 10000000u;
  f.pilot_step = pilot_step;
  f.num_outputs = 2;
  f.y[0] = 0.01;
  f.y[1] = 0.0;
  f.valid_mask = 3;
  dds_write(w_sen, &f);
}

static void pilot(uint64_t run, uint64_t step) {
  clearrig_idl_PilotCommand p = {run, step, (uint64_t)now_ns(), 0.05, 20.0};
  dds_write(w_pil, &p);
}

int main(int argc, char **argv) {
  int domain = 0;
  const char *config = NULL;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--domain") == 0 && i + 1 < argc) domain = atoi(argv[++i]);
    else if (strcmp(argv[i], "--config") == 0 && i + 1 < argc) config = argv[++i];
    else {
      fprintf(stderr, "scas_probe: unknown option '%s'\n", argv[i]);
      return 2;
    }
  }
  if (config) {
    char uri[4096];
    snprintf(uri, sizeof uri, "file://%s", config);
    if (dds_create_domain((dds_domainid_t)domain, uri) < 0) return 1;
  }
  pp = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (pp < 0) return 1;
  dds_entity_t t_cfg = dds_create_topic(pp, &clearrig_idl_PlantConfig_desc, "clearrig/config", NULL, NULL);
  dds_entity_t t_ctl = dds_create_topic(pp, &clearrig_idl_RunControl_desc, "clearrig/control", NULL, NULL);
  dds_entity_t t_sen = dds_create_topic(pp, &clearrig_idl_SensorFrame_desc, "clearrig/sensors", NULL, NULL);
  dds_entity_t t_act = dds_create_topic(pp, &clearrig_idl_ActuatorFrame_desc, "clearrig/actuators", NULL, NULL);
  dds_entity_t t_pil = dds_create_topic(pp, &clearrig_idl_PilotCommand_desc, "clearrig/pilot", NULL, NULL);
  dds_entity_t t_sta = dds_create_topic(pp, &clearrig_idl_NodeStatus_desc, "clearrig/status", NULL, NULL);
  dds_qos_t *q;
  q = qos(1, 1); w_cfg = dds_create_writer(pp, t_cfg, q, NULL); dds_delete_qos(q);
  q = qos(0, 16); w_ctl = dds_create_writer(pp, t_ctl, q, NULL); dds_delete_qos(q);
  q = qos(0, 4096); w_sen = dds_create_writer(pp, t_sen, q, NULL); w_pil = dds_create_writer(pp, t_pil, q, NULL); dds_delete_qos(q);
  q = qos(0, 4096);
  dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_TOPIC, DDS_MSECS(500));
  r_act = dds_create_reader(pp, t_act, q, NULL);
  dds_delete_qos(q);
  q = qos(1, 1); r_sta = dds_create_reader(pp, t_sta, q, NULL); dds_delete_qos(q);

  check(wait_status(clearrig_idl_NODE_UNCONFIGURED, 0, NULL, 5000, NULL), "SCAS found, UNCONFIGURED (M2)");
  dds_sleepfor(DDS_MSECS(300));  /* let the SCAS's config/control readers match ours */

  /* M3: a refused configuration. */
  clearrig_idl_PlantConfig c = make_config(101);
  c.theta_output = 5;
  dds_write(w_cfg, &c);
  clearrig_idl_NodeStatus s;
  int ok = wait_status(clearrig_idl_NODE_FAULT, 0, NULL, 3000, &s);  /* run_id: 101 or 0 */
  check(ok && s.fault_code == 3, "refused configuration: FAULT, fault_code 3 (M3)");
  if (ok) printf("      run_id %" PRIu64 ", message \"%s\"\n", s.run_id, s.message);

  /* A2: a frame whose pilot command never comes. */
  c = make_config(102);
  dds_write(w_cfg, &c);
  check(wait_status(clearrig_idl_NODE_READY, 102, "configured", 4000, NULL), "READY \"configured\" (M3, T4)");
  command(clearrig_idl_CMD_START, 102);
  check(wait_status(clearrig_idl_NODE_RUNNING, 102, NULL, 2000, NULL), "CMD_START: RUNNING (M4)");
  int64_t t0 = now_ns();
  frame(102, 0, 0);
  ok = wait_status(clearrig_idl_NODE_FAULT, 102, NULL, 5000, &s);
  double waited = (double)(now_ns() - t0) / 1e9;
  check(ok && s.fault_code == 5 && waited > 2.9, "pilot command missing: FAULT, fault_code 5 after 3 s (A2)");
  printf("      after %.2f s, message \"%s\"\n", waited, ok ? s.message : "");
  check(count_answers(200, 102, NULL) == 0, "the frame without its pilot command is not answered (A2)");
  command(clearrig_idl_CMD_ABORT, 102);
  check(wait_status(clearrig_idl_NODE_READY, 102, NULL, 2000, NULL), "CMD_ABORT from FAULT: READY (M6)");

  /* A1, M4, M5: frames of another run are not answered; a 10-step run to its end. */
  c = make_config(103);
  dds_write(w_cfg, &c);
  check(wait_status(clearrig_idl_NODE_READY, 103, "configured", 4000, NULL), "READY for run 103");
  pilot(999, 0);
  frame(999, 0, 0);
  check(count_answers(300, 999, NULL) == 0, "a frame of another run is not answered (A1)");
  pilot(103, 0);
  frame(103, 0, 0);  /* no CMD_START: the step-0 frame starts the run (M4) */
  uint64_t last = 0;
  int n = count_answers(300, 103, &last);
  for (uint64_t k = 1; k < 10; ++k) frame(103, k, 0);
  n += count_answers(500, 103, &last);
  check(n == 10 && last == 9, "10 frames, 10 answers, the last for step 9 (A1, M4)");
  check(wait_status(clearrig_idl_NODE_READY, 103, "done", 2000, NULL), "READY \"done\" after the last frame (M5)");
  frame(103, 5, 0);
  check(count_answers(300, 103, NULL) == 0, "a late frame (step 5) after the end does not restart the run (M6)");

  /* M8 */
  command(clearrig_idl_CMD_SHUTDOWN, 0);
  check(wait_status(clearrig_idl_NODE_UNCONFIGURED, 0, "exiting", 2000, NULL), "CMD_SHUTDOWN: \"exiting\" (M8)");

  dds_delete(pp);
  printf("%s: %d check(s) failed\n", g_failures ? "FAIL" : "PASS", g_failures);
  return g_failures ? 1 : 0;
}
