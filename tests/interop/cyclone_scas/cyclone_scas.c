/* cyclone-scas: a ClearRig SCAS node in C on Eclipse Cyclone DDS 0.10, written from
   docs/icd.md ("SCAS implementation rules") and idl/clearrig.idl only. It replaces rig-scas:
   reads clearrig/config, control, sensors and pilot, writes clearrig/actuators and status.
   README.md in this directory: build, run, configuration. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <pthread.h>
#include <semaphore.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dds/dds.h"
#include "clearrig.h"
#include "scas_law.h"

#define STEP_TIMEOUT_NS INT64_C(3000000000)   /* A2, T4: the lockstep step timeout (3 s) */
#define STATUS_PERIOD_NS INT64_C(100000000)   /* M1: at least every 200 ms */
#define ASSERT_PERIOD_NS INT64_C(50000000)    /* T1: at least every 100 ms */
#define WAIT_NS INT64_C(20000000)             /* longest sleep of the loop */
#define WATCHDOG_NS INT64_C(800000000)        /* M8: leave within 1 s whatever happens */
#define FRAME_DEPTH 4096
#define PILOT_KEEP 4096                       /* A2: keep at least the last 4096 commands */
#define TAKE_BATCH 64

#ifndef CYCLONE_SCAS_DEFAULT_CONFIG
#define CYCLONE_SCAS_DEFAULT_CONFIG ""
#endif

typedef clearrig_idl_PlantConfig PlantConfig;
typedef clearrig_idl_RunControl RunControl;
typedef clearrig_idl_SensorFrame SensorFrame;
typedef clearrig_idl_ActuatorFrame ActuatorFrame;
typedef clearrig_idl_PilotCommand PilotCommand;
typedef clearrig_idl_NodeStatus NodeStatus;

/* ---- signals and the watchdog (M8) ---------------------------------------------------- */

static volatile sig_atomic_t g_stop = 0;
static sem_t g_stop_sem;
static dds_entity_t g_wake = 0;  /* guard condition that wakes the main loop */

static void on_signal(int sig) {
  (void)sig;
  if (!g_stop) {
    g_stop = 1;
    sem_post(&g_stop_sem);  /* async-signal-safe */
  }
}

static void *watchdog(void *arg) {
  (void)arg;
  while (sem_wait(&g_stop_sem) != 0 && errno == EINTR) {
  }
  if (g_wake) dds_set_guardcondition(g_wake, true);
  struct timespec ts = {0, (long)WATCHDOG_NS};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
  fprintf(stderr, "cyclone-scas: watchdog: still running 0.8 s after the stop request, exiting\n");
  _exit(0);
  return NULL;
}

static int64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * INT64_C(1000000000) + ts.tv_nsec;
}

/* ---- the node ------------------------------------------------------------------------- */

typedef struct {
  /* options */
  int domain;
  const char *config_file;
  scas_variant variant;
  const char *name;
  int verbose;

  /* DDS */
  dds_entity_t pp, ws;
  dds_entity_t t_cfg, t_ctl, t_sen, t_act, t_pil, t_sta;
  dds_entity_t r_cfg, r_ctl, r_sen, r_pil, w_act, w_sta;
  dds_entity_t rc_cfg, rc_ctl, rc_sen, rc_pil;
  dds_duration_t offered_deadline;

  /* state machine */
  uint32_t node_id;
  uint32_t state;
  uint32_t fault_code;
  char message[64];
  uint64_t run_id;        /* configured (or refused) run, 0 = none */
  int has_cfg;            /* a valid configuration is held */
  int matching;           /* M3/T4: configured, waiting for the matches before READY */
  int64_t matching_since;
  PlantConfig cfg;
  int answered;           /* a frame of the current flight was answered */
  uint64_t last_step;
  uint64_t loops;
  scas_law_state law;

  /* pilot commands of the run (ring, A2) */
  PilotCommand pilots[PILOT_KEEP];
  size_t n_pilots, pilot_head;  /* head = index of the oldest */
  int64_t pilot_wait_since;     /* 0 = not waiting */

  /* frames taken, not yet handled */
  SensorFrame frames[FRAME_DEPTH];
  size_t n_frames, frame_head;

  int64_t last_status, last_assert;
  int shutdown;
} Node;

static void logf_(const Node *n, const char *fmt, ...) {
  if (!n->verbose) return;
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "cyclone-scas: ");
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

static const char *state_name(uint32_t s) {
  switch (s) {
    case clearrig_idl_NODE_UNCONFIGURED: return "UNCONFIGURED";
    case clearrig_idl_NODE_READY: return "READY";
    case clearrig_idl_NODE_RUNNING: return "RUNNING";
    case clearrig_idl_NODE_FAULT: return "FAULT";
    default: return "?";
  }
}

static void copy_name(char *dst, size_t size, const char *src) {
  size_t i = 0;
  for (; i + 1 < size && src[i]; ++i) dst[i] = src[i];
  for (; i < size; ++i) dst[i] = '\0';  /* NUL-terminated, NUL-padded */
}

static void publish_status(Node *n) {
  NodeStatus s;
  memset(&s, 0, sizeof s);
  s.node_id = n->node_id;
  s.kind = clearrig_idl_NODE_KIND_SCAS;
  copy_name(s.name, sizeof s.name, n->name);
  s.state = n->state;
  s.run_id = n->run_id;
  s.step = n->last_step;
  s.timestamp_ns = (uint64_t)now_ns();
  s.loops = n->loops;
  s.fault_code = n->fault_code;
  copy_name(s.message, sizeof s.message, n->message);
  dds_return_t rc = dds_write(n->w_sta, &s);
  if (rc < 0) fprintf(stderr, "cyclone-scas: status write: %s\n", dds_strretcode(rc));
  n->last_status = now_ns();
}

static void set_state(Node *n, uint32_t state, uint32_t fault_code, const char *message) {
  n->state = state;
  n->fault_code = fault_code;
  copy_name(n->message, sizeof n->message, message);
  logf_(n, "state %s run %" PRIu64 " fault %u \"%s\"", state_name(state), n->run_id, fault_code,
        n->message);
  publish_status(n);
}

/* L6: the law at the first frame of a flight. The pilot commands are kept: the plant may
   publish the run's first command before the SCAS has seen CMD_START (other writer, other
   topic), so they are dropped only at the end of a flight (clear_pilots). */
static void reset_flight(Node *n) {
  scas_law_reset(&n->law);
  n->answered = 0;
  n->loops = 0;
  n->pilot_wait_since = 0;
}

static void clear_pilots(Node *n) { n->n_pilots = n->pilot_head = 0; }

/* ---- QoS and entities (W1, W3, T2) ------------------------------------------------------ */

static dds_qos_t *base_qos(int transient_local, int32_t depth) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  const dds_data_representation_id_t xcdr1[1] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, xcdr1);  /* W1: what Fast DDS 2.9 reads and writes */
  return q;
}

static void die_dds(const char *what, dds_return_t rc) {
  fprintf(stderr, "cyclone-scas: %s: %s\n", what, dds_strretcode(rc));
  exit(1);
}

static dds_entity_t make_reader(Node *n, dds_entity_t topic, int transient_local, int32_t depth,
                                dds_entity_t *cond) {
  dds_qos_t *q = base_qos(transient_local, depth);
  dds_entity_t r = dds_create_reader(n->pp, topic, q, NULL);
  dds_delete_qos(q);
  if (r < 0) die_dds("create reader", r);
  *cond = dds_create_readcondition(r, DDS_ANY_STATE);
  if (*cond < 0) die_dds("create read condition", *cond);
  dds_return_t rc = dds_waitset_attach(n->ws, *cond, r);
  if (rc < 0) die_dds("waitset attach", rc);
  return r;
}

/* T1, T2: the actuator writer, with DEADLINE offered (DDS_INFINITY for lockstep). */
static void make_actuator_writer(Node *n, dds_duration_t deadline) {
  if (n->w_act > 0) {
    dds_return_t rc = dds_delete(n->w_act);
    if (rc < 0) die_dds("delete actuator writer", rc);
    n->w_act = 0;
  }
  dds_qos_t *q = base_qos(0, FRAME_DEPTH);
  dds_qset_resource_limits(q, FRAME_DEPTH, 1, FRAME_DEPTH);
  dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_TOPIC, DDS_MSECS(500));
  dds_qset_deadline(q, deadline);
  n->w_act = dds_create_writer(n->pp, n->t_act, q, NULL);
  dds_delete_qos(q);
  if (n->w_act < 0) die_dds("create actuator writer", n->w_act);
  n->offered_deadline = deadline;
  dds_assert_liveliness(n->w_act);
  n->last_assert = now_ns();
  logf_(n, "actuator writer offers deadline %" PRId64 " ns", (int64_t)deadline);
}

static void create_entities(Node *n) {
  dds_entity_t dom = 0;
  if (n->config_file && n->config_file[0]) {
    size_t len = strlen(n->config_file) + 8;
    char *uri = malloc(len);
    if (!uri) exit(1);
    snprintf(uri, len, "file://%s", n->config_file);
    dom = dds_create_domain((dds_domainid_t)n->domain, uri);
    free(uri);
    if (dom < 0) die_dds("create domain (config file)", dom);
  }
  dds_qos_t *pq = dds_create_qos();
  dds_qset_entity_name(pq, n->name);  /* the participant name peers show (self-check --peers) */
  n->pp = dds_create_participant((dds_domainid_t)n->domain, pq, NULL);
  dds_delete_qos(pq);
  if (n->pp < 0) die_dds("create participant", n->pp);
  n->ws = dds_create_waitset(n->pp);
  g_wake = dds_create_guardcondition(n->pp);
  if (n->ws < 0 || g_wake < 0) die_dds("create waitset", n->ws < 0 ? n->ws : g_wake);
  dds_waitset_attach(n->ws, g_wake, 0);
  if (g_stop) dds_set_guardcondition(g_wake, true);

  n->t_cfg = dds_create_topic(n->pp, &clearrig_idl_PlantConfig_desc, "clearrig/config", NULL, NULL);
  n->t_ctl = dds_create_topic(n->pp, &clearrig_idl_RunControl_desc, "clearrig/control", NULL, NULL);
  n->t_sen = dds_create_topic(n->pp, &clearrig_idl_SensorFrame_desc, "clearrig/sensors", NULL, NULL);
  n->t_act = dds_create_topic(n->pp, &clearrig_idl_ActuatorFrame_desc, "clearrig/actuators", NULL, NULL);
  n->t_pil = dds_create_topic(n->pp, &clearrig_idl_PilotCommand_desc, "clearrig/pilot", NULL, NULL);
  n->t_sta = dds_create_topic(n->pp, &clearrig_idl_NodeStatus_desc, "clearrig/status", NULL, NULL);
  if (n->t_cfg < 0 || n->t_ctl < 0 || n->t_sen < 0 || n->t_act < 0 || n->t_pil < 0 || n->t_sta < 0)
    die_dds("create topic", DDS_RETCODE_ERROR);

  n->r_cfg = make_reader(n, n->t_cfg, 1, 1, &n->rc_cfg);
  n->r_ctl = make_reader(n, n->t_ctl, 0, 16, &n->rc_ctl);
  n->r_sen = make_reader(n, n->t_sen, 0, FRAME_DEPTH, &n->rc_sen);
  n->r_pil = make_reader(n, n->t_pil, 0, PILOT_KEEP, &n->rc_pil);

  dds_qos_t *q = base_qos(1, 1);
  n->w_sta = dds_create_writer(n->pp, n->t_sta, q, NULL);
  dds_delete_qos(q);
  if (n->w_sta < 0) die_dds("create status writer", n->w_sta);

  make_actuator_writer(n, DDS_INFINITY);
}

/* ---- configuration (M3, T2, T4) ----------------------------------------------------------- */

static void drop_frames(Node *n) { n->n_frames = n->frame_head = 0; }

static void on_config(Node *n, const PlantConfig *c) {
  n->run_id = c->run_id;
  n->last_step = 0;
  drop_frames(n);
  reset_flight(n);
  clear_pilots(n);
  const char *problem = scas_config_problem(c);
  if (problem) {
    n->run_id = 0;  /* M1: no run is configured (rig-scas reports 0 too) */
    n->has_cfg = 0;
    n->matching = 0;
    char msg[64];
    snprintf(msg, sizeof msg, "bad configuration: %s", problem);
    set_state(n, clearrig_idl_NODE_FAULT, 3, msg);
    return;
  }
  n->cfg = *c;
  n->has_cfg = 1;
  /* T2 */
  dds_duration_t deadline = DDS_INFINITY;
  if (c->mode == clearrig_idl_STEP_REALTIME)
    deadline = (dds_duration_t)floor(1e9 * (double)c->frame_divider / c->plant_rate_hz);
  if (deadline != n->offered_deadline) make_actuator_writer(n, deadline);
  n->matching = 1;
  n->matching_since = now_ns();
  logf_(n, "configuration run %" PRIu64 " mode %u rate %g divider %u steps %" PRIu64
        " variant %s", c->run_id, c->mode, c->plant_rate_hz, c->frame_divider, c->num_steps,
        scas_variant_name(n->variant));
  set_state(n, clearrig_idl_NODE_UNCONFIGURED, 0, "configuring: waiting for matches");
}

static void check_matching(Node *n) {
  if (!n->matching) return;
  dds_subscription_matched_status_t ss, sp;
  dds_publication_matched_status_t pa;
  int ok = dds_get_subscription_matched_status(n->r_sen, &ss) == 0 &&
           dds_get_subscription_matched_status(n->r_pil, &sp) == 0 &&
           dds_get_publication_matched_status(n->w_act, &pa) == 0;
  if (ok && ss.current_count > 0 && sp.current_count > 0 && pa.current_count > 0) {
    n->matching = 0;
    set_state(n, clearrig_idl_NODE_READY, 0, "configured");
    return;
  }
  if (now_ns() - n->matching_since > STEP_TIMEOUT_NS) {
    n->matching = 0;
    n->has_cfg = 0;
    char msg[64];
    snprintf(msg, sizeof msg, "not matched in 3 s (sensors %u pilot %u actuators %u)",
             ok ? ss.current_count : 0, ok ? sp.current_count : 0, ok ? pa.current_count : 0);
    set_state(n, clearrig_idl_NODE_FAULT, 1, msg);
  }
}

/* ---- control (M4, M6, M7, M8) --------------------------------------------------------------- */

static void on_control(Node *n, const RunControl *c) {
  logf_(n, "control command %u run %" PRIu64 " seq %" PRIu64, c->command, c->run_id,
        c->command_seq);
  switch (c->command) {
    case clearrig_idl_CMD_START:
      if (n->has_cfg && !n->matching && n->state == clearrig_idl_NODE_READY &&
          (c->run_id == n->run_id || c->run_id == 0)) {
        reset_flight(n);
        set_state(n, clearrig_idl_NODE_RUNNING, 0, "running");
      }
      break;
    case clearrig_idl_CMD_STOP:
    case clearrig_idl_CMD_ABORT:
      if (n->has_cfg && !n->matching && (c->run_id == n->run_id || c->run_id == 0)) {
        drop_frames(n);
        reset_flight(n);
        clear_pilots(n);
        set_state(n, clearrig_idl_NODE_READY, 0, "ready");
      }
      break;
    case clearrig_idl_CMD_RESET:
      n->has_cfg = 0;
      n->matching = 0;
      n->run_id = 0;
      n->last_step = 0;
      drop_frames(n);
      reset_flight(n);
      clear_pilots(n);
      set_state(n, clearrig_idl_NODE_UNCONFIGURED, 0, "reset");
      break;
    case clearrig_idl_CMD_SHUTDOWN:
      n->shutdown = 1;
      break;
    default:
      break;
  }
}

/* ---- frames (A1-A3, L*, M4, M5) ---------------------------------------------------------------- */

static const PilotCommand *find_pilot(const Node *n, uint64_t step) {
  for (size_t k = n->n_pilots; k-- > 0;) {
    const PilotCommand *p = &n->pilots[(n->pilot_head + k) % PILOT_KEEP];
    if (p->step == step) return p;
  }
  return NULL;
}

static void add_pilot(Node *n, const PilotCommand *p) {
  if (!n->has_cfg || p->run_id != n->run_id) return;
  if (n->n_pilots == PILOT_KEEP) {
    n->pilot_head = (n->pilot_head + 1) % PILOT_KEEP;
    --n->n_pilots;
  }
  n->pilots[(n->pilot_head + n->n_pilots) % PILOT_KEEP] = *p;
  ++n->n_pilots;
}

/* Returns 1 when the head frame was consumed, 0 when it must wait for its pilot command. */
static int handle_frame(Node *n, const SensorFrame *f) {
  if (!n->has_cfg || n->matching || f->run_id != n->run_id) return 1;   /* A1 */
  if (n->state == clearrig_idl_NODE_READY) {
    if (f->step != 0) return 1;  /* M4, M6: only the step-0 frame (re)starts a run */
    reset_flight(n);
    set_state(n, clearrig_idl_NODE_RUNNING, 0, "running");              /* M4 */
  }
  if (n->state != clearrig_idl_NODE_RUNNING) return 1;
  if (n->answered && f->step <= n->last_step) return 1;                 /* once, in order */
  const PilotCommand *p = find_pilot(n, f->pilot_step);                 /* A2 */
  if (!p) {
    int64_t t = now_ns();
    if (!n->pilot_wait_since) n->pilot_wait_since = t;
    if (t - n->pilot_wait_since <= STEP_TIMEOUT_NS) return 0;
    n->pilot_wait_since = 0;
    n->last_step = f->step;
    drop_frames(n);
    set_state(n, clearrig_idl_NODE_FAULT, 5, "pilot command missing");
    return 1;
  }
  n->pilot_wait_since = 0;

  ActuatorFrame a;
  memset(&a, 0, sizeof a);
  scas_law_step(n->variant, &n->cfg, f, p, &n->law, &a);
  a.run_id = f->run_id;
  a.step = f->step;
  a.timestamp_sample_ns = f->timestamp_sample_ns;
  a.timestamp_ns = (uint64_t)now_ns();
  dds_return_t rc = dds_write(n->w_act, &a);
  if (rc < 0) fprintf(stderr, "cyclone-scas: actuator write: %s\n", dds_strretcode(rc));
  n->last_assert = now_ns();
  n->answered = 1;
  n->last_step = f->step;
  ++n->loops;
  if (f->step + n->cfg.frame_divider >= n->cfg.num_steps) {              /* M5 */
    uint64_t loops = n->loops;
    reset_flight(n);
    clear_pilots(n);
    n->loops = loops;
    set_state(n, clearrig_idl_NODE_READY, 0, "done");
  }
  return 1;
}

/* ---- the loop ------------------------------------------------------------------------------ */

static void take_all(Node *n) {
  void *ptrs[TAKE_BATCH];
  dds_sample_info_t info[TAKE_BATCH];
  dds_return_t k;

  /* Control before configuration: a RESET then a new configuration arrive in that order. */
  static RunControl ctl[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) ptrs[i] = &ctl[i];
  while ((k = dds_take(n->r_ctl, ptrs, info, TAKE_BATCH, TAKE_BATCH)) > 0)
    for (int i = 0; i < k; ++i)
      if (info[i].valid_data) on_control(n, &ctl[i]);

  static PlantConfig cfg[1];
  ptrs[0] = &cfg[0];
  while ((k = dds_take(n->r_cfg, ptrs, info, 1, 1)) > 0)
    if (info[0].valid_data) on_config(n, &cfg[0]);

  static PilotCommand pil[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) ptrs[i] = &pil[i];
  while ((k = dds_take(n->r_pil, ptrs, info, TAKE_BATCH, TAKE_BATCH)) > 0)
    for (int i = 0; i < k; ++i)
      if (info[i].valid_data) add_pilot(n, &pil[i]);

  static SensorFrame sen[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) ptrs[i] = &sen[i];
  for (;;) {
    size_t room = FRAME_DEPTH - n->n_frames;
    if (room == 0) break;
    uint32_t max = room < TAKE_BATCH ? (uint32_t)room : TAKE_BATCH;
    k = dds_take(n->r_sen, ptrs, info, max, max);
    if (k <= 0) break;
    for (int i = 0; i < k; ++i) {
      if (!info[i].valid_data) continue;
      n->frames[(n->frame_head + n->n_frames) % FRAME_DEPTH] = sen[i];
      ++n->n_frames;
    }
  }
}

static void run(Node *n) {
  dds_attach_t triggered[8];
  n->state = clearrig_idl_NODE_UNCONFIGURED;
  set_state(n, clearrig_idl_NODE_UNCONFIGURED, 0, "started");  /* M2 */
  while (!g_stop && !n->shutdown) {
    int waiting_pilot = n->pilot_wait_since != 0;
    dds_duration_t wait = waiting_pilot ? DDS_MSECS(1) : WAIT_NS;
    dds_return_t rc = dds_waitset_wait(n->ws, triggered, 8, wait);
    if (rc < 0) die_dds("waitset wait", rc);
    if (g_stop) break;
    take_all(n);
    if (n->shutdown) break;
    check_matching(n);
    while (n->n_frames > 0) {
      if (!handle_frame(n, &n->frames[n->frame_head])) break;
      if (n->n_frames == 0) break;  /* dropped by a fault */
      n->frame_head = (n->frame_head + 1) % FRAME_DEPTH;
      --n->n_frames;
    }
    int64_t t = now_ns();
    if (t - n->last_assert >= ASSERT_PERIOD_NS) {  /* T1 */
      dds_assert_liveliness(n->w_act);
      n->last_assert = t;
    }
    if (t - n->last_status >= STATUS_PERIOD_NS) publish_status(n);  /* M1 */
  }
  /* M8 */
  set_state(n, clearrig_idl_NODE_UNCONFIGURED, 0, "exiting");
  dds_wait_for_acks(n->w_sta, DDS_MSECS(300));
}

/* ---- options ------------------------------------------------------------------------------- */

static void usage(FILE *out) {
  fprintf(out,
          "cyclone-scas: ClearRig SCAS node on Cyclone DDS (docs/icd.md, SCAS implementation rules)\n"
          "Usage: cyclone-scas [OPTIONS]\n"
          "  --domain N       DDS domain id, 0..232 (default 0)\n"
          "  --config FILE    Cyclone DDS XML configuration (default: $CYCLONEDDS_URI if set,\n"
          "                   else %s)\n"
          "  --variant NAME   law variant: reference (default), no-antiwindup,\n"
          "                   integrator-after-update, ignore-valid-mask, wrong-sign,\n"
          "                   own-tables (k_p 0.2 %% high: a table of its own, ICD L10)\n"
          "  --name NAME      node name in the status (default cyclone-scas)\n"
          "  --verbose        log state changes and commands to stderr\n"
          "  --help           this text\n",
          CYCLONE_SCAS_DEFAULT_CONFIG[0] ? CYCLONE_SCAS_DEFAULT_CONFIG : "(none)");
}

static const char *need_arg(int argc, char **argv, int *i) {
  if (*i + 1 >= argc) {
    fprintf(stderr, "cyclone-scas: option %s needs a value\n", argv[*i]);
    exit(2);
  }
  return argv[++*i];
}

int main(int argc, char **argv) {
  static Node node;
  Node *n = &node;
  n->name = "cyclone-scas";
  n->variant = SCAS_REFERENCE;
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (strcmp(a, "--domain") == 0) {
      const char *v = need_arg(argc, argv, &i);
      char *end = NULL;
      long d = strtol(v, &end, 10);
      if (!*v || *end || d < 0 || d > 232) {
        fprintf(stderr, "cyclone-scas: --domain %s: not an integer in 0..232\n", v);
        return 2;
      }
      n->domain = (int)d;
    } else if (strcmp(a, "--config") == 0) {
      n->config_file = need_arg(argc, argv, &i);
    } else if (strcmp(a, "--variant") == 0) {
      const char *v = need_arg(argc, argv, &i);
      int var = scas_variant_from_name(v);
      if (var < 0) {
        fprintf(stderr, "cyclone-scas: --variant %s: unknown variant\n", v);
        return 2;
      }
      n->variant = (scas_variant)var;
    } else if (strcmp(a, "--name") == 0) {
      n->name = need_arg(argc, argv, &i);
    } else if (strcmp(a, "--verbose") == 0) {
      n->verbose = 1;
    } else {
      fprintf(stderr, "cyclone-scas: unknown option '%s' (--help lists the options)\n", a);
      return 2;
    }
  }
  if (!n->config_file) {
    const char *uri = getenv("CYCLONEDDS_URI");
    if (!uri || !*uri) {
      if (!CYCLONE_SCAS_DEFAULT_CONFIG[0]) {
        fprintf(stderr, "cyclone-scas: no configuration: give --config FILE or CYCLONEDDS_URI\n");
        return 2;
      }
      n->config_file = CYCLONE_SCAS_DEFAULT_CONFIG;
    }
  }
  if (n->config_file && access(n->config_file, R_OK) != 0) {
    fprintf(stderr, "cyclone-scas: --config %s: %s\n", n->config_file, strerror(errno));
    return 2;
  }

  if (sem_init(&g_stop_sem, 0, 0) != 0) return 1;
  pthread_t wd;
  if (pthread_create(&wd, NULL, watchdog, NULL) != 0) return 1;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);

  n->node_id = (uint32_t)getpid();
  create_entities(n);
  logf_(n, "domain %d node_id %u variant %s", n->domain, n->node_id, scas_variant_name(n->variant));
  run(n);
  dds_delete(n->pp);
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  return 0;
}
