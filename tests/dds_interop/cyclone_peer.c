/* A third-party DDS peer for the interoperability test: Eclipse Cyclone DDS (C API), with types that
 * idlc generated from io/dds/idl/ (through tests/dds_interop/ros2_dds_idl.cmake, which gives them the
 * ROS 2 type names). It plays the vehicle and a ROS 2-style display at once, against `auvgrav live`:
 *
 *   - publishes every sample of INPUT on rt/auvgrav/triax and rt/auvgrav/nav (reliable, volatile,
 *     keep-all writers), waits until they are acknowledged, then deletes its writers (so live sees its
 *     publishers leave and stops);
 *   - subscribes to rt/auvgrav/gravity (reliable, volatile) and rt/auvgrav/status (reliable,
 *     transient-local) and writes every sample it received to OUTPUT, doubles as C99 hex floats (%a,
 *     exact), until the gravity writer has gone (live exited);
 *   - reads the DDS builtin discovery topics and writes each remote endpoint it saw (topic, type name,
 *     reliability, durability) to OUTPUT: what the wire says, as any DDS tool would see it.
 *
 * Usage: auvgrav_cyclone_peer DOMAIN INPUT OUTPUT [TIMEOUT_S]
 * INPUT lines (fields separated by blanks, doubles in any strtod form, %a preferred):
 *   T t_ns ax_mps2 ay_mps2 az_mps2 v_mps2 temp_degc seq status
 *   N t_ns lat_deg lon_deg depth_m v_east_mps v_north_mps v_up_mps heading_deg pitch_deg roll_deg quality
 * OUTPUT lines:
 *   G <the 19 GravityOutput fields in IDL order>
 *   S <the EngineStatus fields in IDL order, rejected[] as 11 numbers, health last (rest of the line)>
 *   E pub|sub <topic> <type name> reliable|best_effort volatile|transient_local|transient|persistent
 *   P <triax published> <nav published>
 * Exit codes: 0 done; 1 usage or I/O error; 2 not matched in time; 3 a write failed; 4 not acknowledged
 * in time; 5 the gravity writer did not go away in time; 6 a DDS entity could not be created.
 * The network (loopback only, in the test) comes from CYCLONEDDS_URI, as for any Cyclone program. */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "EngineStatus.h"
#include "GravityOutput.h"
#include "NavSolution.h"
#include "TriaxSample.h"
#include "dds/dds.h"

#define MAX_LINE 4096
#define TAKE_BATCH 64

static const char* const kTopicTriax = "rt/auvgrav/triax";
static const char* const kTopicNav = "rt/auvgrav/nav";
static const char* const kTopicGravity = "rt/auvgrav/gravity";
static const char* const kTopicStatus = "rt/auvgrav/status";

static FILE* g_out = NULL;
static long g_gravity = 0, g_status = 0;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_ms(int ms) {
  struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

static int check_entity(dds_entity_t e, const char* what) {
  if (e < 0) {
    fprintf(stderr, "cyclone_peer: cannot create %s: %s\n", what, dds_strretcode(e));
    exit(6);
  }
  return e;
}

/* Takes everything available on the gravity and status readers and writes it to g_out. */
static void drain(dds_entity_t gravity_rd, dds_entity_t status_rd) {
  void* buf[TAKE_BATCH];
  dds_sample_info_t info[TAKE_BATCH];
  for (;;) {
    memset(buf, 0, sizeof buf);
    const dds_return_t n = dds_take(gravity_rd, buf, info, TAKE_BATCH, TAKE_BATCH);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auvgrav_msgs_msg_dds__GravityOutput_* g = buf[i];
      fprintf(g_out, "G %" PRId64 " %a %a %a %" PRId32 " %a %a %a %a %a %a %a %a %a %a %a %a %a %" PRIu32 "\n",
              g->t_ns, g->lat_deg, g->lon_deg, g->depth_m, g->line_id, g->heading_deg, g->speed_mps, g->g_obs_mps2,
              g->kinematic_mps2, g->eotvos_mps2, g->gamma_surface_mps2, g->free_water_mps2, g->tide_mps2,
              g->drift_mps2, g->thermal_mps2, g->anomaly_mps2, g->sigma_mps2, g->half_wavelength_m, g->flags);
      ++g_gravity;
    }
    dds_return_loan(gravity_rd, buf, n);
  }
  for (;;) {
    memset(buf, 0, sizeof buf);
    const dds_return_t n = dds_take(status_rd, buf, info, TAKE_BATCH, TAKE_BATCH);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auvgrav_msgs_msg_dds__EngineStatus_* s = buf[i];
      fprintf(g_out, "S %" PRId64 " %lld %lld %lld %lld", s->t_ns, (long long)s->triax_in, (long long)s->triax_used,
              (long long)s->nav_in, (long long)s->nav_used);
      for (size_t k = 0; k < sizeof s->rejected / sizeof s->rejected[0]; ++k) fprintf(g_out, " %lld", (long long)s->rejected[k]);
      fprintf(g_out, " %lld %lld %lld %lld %a %a %a %a %a %" PRIu32 " %" PRIu32 " %s\n", (long long)s->triax_gaps,
              (long long)s->nav_gaps, (long long)s->outputs, (long long)s->outputs_flagged, s->lag_s, s->drift_b0_mps2,
              s->drift_b1_mps2_per_day, s->thermal_c_mps2_per_k, s->thermal_d_mps2_per_kps, s->triax_publishers,
              s->nav_publishers, s->health);
      ++g_status;
    }
    dds_return_loan(status_rd, buf, n);
  }
}

/* Writes every endpoint seen on a builtin discovery topic (remote ones only: ours are left out by
 * participant key). */
static void dump_endpoints(dds_entity_t builtin_rd, const char* kind, const dds_guid_t* own_participant) {
  void* buf[TAKE_BATCH];
  dds_sample_info_t info[TAKE_BATCH];
  for (;;) {
    memset(buf, 0, sizeof buf);
    const dds_return_t n = dds_take(builtin_rd, buf, info, TAKE_BATCH, TAKE_BATCH);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const dds_builtintopic_endpoint_t* e = buf[i];
      if (memcmp(&e->participant_key, own_participant, sizeof *own_participant) == 0) continue;
      dds_reliability_kind_t rel = DDS_RELIABILITY_BEST_EFFORT;
      dds_duration_t blocking = 0;
      dds_durability_kind_t dur = DDS_DURABILITY_VOLATILE;
      dds_qget_reliability(e->qos, &rel, &blocking);
      dds_qget_durability(e->qos, &dur);
      static const char* const dur_names[] = {"volatile", "transient_local", "transient", "persistent"};
      fprintf(g_out, "E %s %s %s %s %s\n", kind, e->topic_name, e->type_name,
              rel == DDS_RELIABILITY_RELIABLE ? "reliable" : "best_effort",
              (unsigned)dur < 4 ? dur_names[dur] : "?");
    }
    dds_return_loan(builtin_rd, buf, n);
  }
}

static int32_t pub_matched(dds_entity_t wr) {
  dds_publication_matched_status_t st;
  return dds_get_publication_matched_status(wr, &st) == DDS_RETCODE_OK ? (int32_t)st.current_count : -1;
}

static int32_t sub_matched(dds_entity_t rd) {
  dds_subscription_matched_status_t st;
  return dds_get_subscription_matched_status(rd, &st) == DDS_RETCODE_OK ? (int32_t)st.current_count : -1;
}

static int parse_fail(const char* path, long line_no, const char* why) {
  fprintf(stderr, "cyclone_peer: %s:%ld: %s\n", path, line_no, why);
  return 1;
}

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5) {
    fprintf(stderr, "usage: %s DOMAIN INPUT OUTPUT [TIMEOUT_S]\n", argv[0]);
    return 1;
  }
  const int domain = atoi(argv[1]);
  const char* input_path = argv[2];
  const double timeout_s = argc == 5 ? atof(argv[4]) : 60.0;
  FILE* in = fopen(input_path, "r");
  if (in == NULL) {
    fprintf(stderr, "cyclone_peer: cannot read '%s': %s\n", input_path, strerror(errno));
    return 1;
  }
  g_out = fopen(argv[3], "w");
  if (g_out == NULL) {
    fprintf(stderr, "cyclone_peer: cannot write '%s': %s\n", argv[3], strerror(errno));
    return 1;
  }

  const dds_entity_t pp = check_entity(dds_create_participant((dds_domainid_t)domain, NULL, NULL), "participant");
  dds_guid_t own;
  dds_get_guid(pp, &own);
  const dds_entity_t t_triax =
      check_entity(dds_create_topic(pp, &auvgrav_msgs_msg_dds__TriaxSample__desc, kTopicTriax, NULL, NULL), kTopicTriax);
  const dds_entity_t t_nav =
      check_entity(dds_create_topic(pp, &auvgrav_msgs_msg_dds__NavSolution__desc, kTopicNav, NULL, NULL), kTopicNav);
  const dds_entity_t t_gravity = check_entity(
      dds_create_topic(pp, &auvgrav_msgs_msg_dds__GravityOutput__desc, kTopicGravity, NULL, NULL), kTopicGravity);
  const dds_entity_t t_status = check_entity(
      dds_create_topic(pp, &auvgrav_msgs_msg_dds__EngineStatus__desc, kTopicStatus, NULL, NULL), kTopicStatus);

  /* Discovery is recorded from the start. */
  const dds_entity_t pubs_rd =
      check_entity(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL), "DCPSPublication reader");
  const dds_entity_t subs_rd =
      check_entity(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL), "DCPSSubscription reader");

  /* Inputs as a vehicle's publishers offer them (io/dds/include/auvgrav/io/dds/dds.hpp): reliable, transient-local
     (a restarting engine gets the backlog), keep-all (nothing overwritten), up to 10 s blocked per write.
     live's input readers are transient-local by default, which a VOLATILE writer (ROS 2's default) does not
     match: for such writers, live takes --volatile-inputs. */
  dds_qos_t* wq = dds_create_qos();
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(wq, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(wq, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t w_triax = check_entity(dds_create_writer(pp, t_triax, wq, NULL), "triax writer");
  dds_entity_t w_nav = check_entity(dds_create_writer(pp, t_nav, wq, NULL), "nav writer");
  dds_delete_qos(wq);

  /* Outputs: reliable; keep-all so that this reader itself never drops what it was sent. */
  dds_qos_t* gq = dds_create_qos();
  dds_qset_reliability(gq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(gq, DDS_DURABILITY_VOLATILE);
  dds_qset_history(gq, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t r_gravity = check_entity(dds_create_reader(pp, t_gravity, gq, NULL), "gravity reader");
  dds_qset_durability(gq, DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_entity_t r_status = check_entity(dds_create_reader(pp, t_status, gq, NULL), "status reader");
  dds_delete_qos(gq);

  int rc = 0;
  const double t0 = now_s();
  while (pub_matched(w_triax) < 1 || pub_matched(w_nav) < 1 || sub_matched(r_gravity) < 1 ||
         sub_matched(r_status) < 1) {
    if (now_s() - t0 > timeout_s) {
      fprintf(stderr, "cyclone_peer: not matched within %.0f s (triax %d, nav %d, gravity %d, status %d)\n", timeout_s,
              pub_matched(w_triax), pub_matched(w_nav), sub_matched(r_gravity), sub_matched(r_status));
      rc = 2;
      goto done;
    }
    sleep_ms(10);
  }
  fprintf(stderr, "cyclone_peer: %.2f s: matched\n", now_s() - t0);
  /* Every endpoint we matched has been discovered by now (disposed ones may lose their data later). */
  dump_endpoints(pubs_rd, "pub", &own);
  dump_endpoints(subs_rd, "sub", &own);

  char line[MAX_LINE];
  long line_no = 0, n_triax = 0, n_nav = 0;
  while (fgets(line, sizeof line, in) != NULL) {
    ++line_no;
    if (line[0] == '\n' || line[0] == '#') continue;
    int used = 0;
    dds_return_t wrc;
    if (line[0] == 'T') {
      auvgrav_msgs_msg_dds__TriaxSample_ s;
      if (sscanf(line, "T %" SCNd64 " %la %la %la %la %la %" SCNu32 " %" SCNu32 " %n", &s.t_ns, &s.ax_mps2, &s.ay_mps2,
                 &s.az_mps2, &s.v_mps2, &s.temp_degc, &s.seq, &s.status, &used) != 8 ||
          line[used] != '\0') {
        rc = parse_fail(input_path, line_no, "not a triax line (T t_ns ax ay az v temp seq status)");
        goto done;
      }
      wrc = dds_write(w_triax, &s);
      ++n_triax;
    } else if (line[0] == 'N') {
      auvgrav_msgs_msg_dds__NavSolution_ s;
      if (sscanf(line, "N %" SCNd64 " %la %la %la %la %la %la %la %la %la %" SCNu32 " %n", &s.t_ns, &s.lat_deg,
                 &s.lon_deg, &s.depth_m, &s.v_east_mps, &s.v_north_mps, &s.v_up_mps, &s.heading_deg, &s.pitch_deg,
                 &s.roll_deg, &s.quality, &used) != 11 ||
          line[used] != '\0') {
        rc = parse_fail(input_path, line_no, "not a nav line (N t_ns lat lon depth ve vn vu heading pitch roll quality)");
        goto done;
      }
      wrc = dds_write(w_nav, &s);
      ++n_nav;
    } else {
      rc = parse_fail(input_path, line_no, "a line must start with T or N");
      goto done;
    }
    if (wrc != DDS_RETCODE_OK) {
      fprintf(stderr, "cyclone_peer: %s:%ld: dds_write: %s\n", input_path, line_no, dds_strretcode(wrc));
      rc = 3;
      goto done;
    }
    if (line_no % 256 == 0) drain(r_gravity, r_status);
  }
  fprintf(g_out, "P %ld %ld\n", n_triax, n_nav);
  if (dds_wait_for_acks(w_triax, DDS_SECS(30)) != DDS_RETCODE_OK ||
      dds_wait_for_acks(w_nav, DDS_SECS(30)) != DDS_RETCODE_OK) {
    fprintf(stderr, "cyclone_peer: the inputs were not acknowledged within 30 s\n");
    rc = 4;
    goto done;
  }
  fprintf(stderr, "cyclone_peer: %.2f s: published and acknowledged %ld triax + %ld nav\n", now_s() - t0, n_triax,
          n_nav);
  /* The vehicle stops: live sees its publishers leave, finishes, and its gravity writer goes away. */
  dds_delete(w_triax);
  dds_delete(w_nav);
  w_triax = w_nav = 0;
  const double t1 = now_s();
  while (sub_matched(r_gravity) > 0) {
    drain(r_gravity, r_status);
    if (now_s() - t1 > timeout_s) {
      fprintf(stderr, "cyclone_peer: the gravity writer was still there %.0f s after the inputs ended\n", timeout_s);
      rc = 5;
      break;
    }
    sleep_ms(10);
  }
  drain(r_gravity, r_status);
  fprintf(stderr, "cyclone_peer: %.2f s: the gravity writer has gone\n", now_s() - t0);

done:
  dump_endpoints(pubs_rd, "pub", &own);
  dump_endpoints(subs_rd, "sub", &own);
  fprintf(stderr, "cyclone_peer: received %ld gravity, %ld status; exit %d\n", g_gravity, g_status, rc);
  dds_delete(pp);
  fclose(in);
  if (fclose(g_out) != 0) {
    fprintf(stderr, "cyclone_peer: cannot write '%s'\n", argv[3]);
    if (rc == 0) rc = 1;
  }
  return rc;
}
