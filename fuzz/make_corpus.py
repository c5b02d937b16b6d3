#!/usr/bin/env python3
"""Writes the seed corpus in fuzz/corpus/ (run from anywhere; the files are committed).

Text targets get small valid and slightly broken files in the documented formats; the binary
targets get their field layout (see each *_fuzz.cpp) filled with values from the forward model,
so that the seeds reach the solvers, plus NaN/inf variants.
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


def f64(*v):
    return struct.pack("<" + "d" * len(v), *v)


def u8(*v):
    return bytes(v)


def u32(*v):
    return struct.pack("<" + "I" * len(v), *v)


NAN, INF = float("nan"), float("inf")

# ---- the model (DESIGN.md) --------------------------------------------------------------
M = -math.log(2) / math.log(math.cos(math.radians(30)))  # 30 deg semi-angle: m ~ 4.82
FOV = math.radians(70)
AREA = 39.7e-6
GAIN = 1.5 ** 2 / math.sin(FOV) ** 2


def k_const(p=1.0, m=M, a=AREA, g=GAIN):
    return p * a * g * (m + 1) / (2 * math.pi)


def rss(vec, led_yaw, pd_yaw, k=None, m=M):
    k = k_const() if k is None else k
    b = math.atan2(vec[1], vec[0])
    wrap = lambda x: math.atan2(math.sin(x), math.cos(x))
    phi, theta = wrap(b + math.pi - led_yaw), wrap(b - pd_yaw)
    d2 = vec[0] ** 2 + vec[1] ** 2
    return k * math.cos(phi) ** m * math.cos(theta) / d2


def heading(yaw):
    return (90 - math.degrees(yaw)) % 360


# ---- solve_csv ----------------------------------------------------------------------------
hdr = ("id,tx_power_w,lambertian_order,rx_area_m2,rx_gain,noise_w,rx_fov_deg,tx_heading1_deg,"
       "rx_heading1_deg,rss1_w,tx_heading2_deg,rx_heading2_deg,rss2_w,range_change_m\n")
v = (8.0, 1.5)
led_yaw = math.pi + 0.05
r1, r2 = rss(v, led_yaw, 0.0), rss(v, led_yaw, 0.2)
t1, t2 = rss(v, led_yaw, 0.0), rss(v, led_yaw - 0.2, 0.0)
rx_row = f"rx,1,{M!r},{AREA!r},{GAIN!r},0,70,{heading(led_yaw)!r},90,{r1!r},{heading(led_yaw)!r},{heading(0.2)!r},{r2!r},\n"
tx_row = f"tx,1,{M!r},{AREA!r},{GAIN!r},0,70,{heading(led_yaw)!r},90,{t1!r},{heading(led_yaw - 0.2)!r},90,{t2!r},\n"
v2 = (9.0, 1.5)
rc_row = f"rc,1,{M!r},{AREA!r},{GAIN!r},0,70,{heading(led_yaw)!r},90,{r1!r},{heading(led_yaw)!r},90,{rss(v2, led_yaw, 0.0)!r},1.0\n"
write("solve_csv", "valid_three_methods.csv", hdr + rx_row + tx_row + rc_row)
write("solve_csv", "minimal_columns.csv",
      "tx_power_w,lambertian_order,rx_area_m2,rx_gain,tx_heading1_deg,rx_heading1_deg,rss1_w,"
      "tx_heading2_deg,rx_heading2_deg,rss2_w\n1,1,1e-4,1,270,90,1e-6,270,100,1.1e-6\n")
write("solve_csv", "bad_fields.csv", hdr +
      "a,0,1,1e-4,1,0,60,180,0,1e-6,180,10,2e-6,\n"
      "b,1,1,1e-4,1,0,95,180,0,1e-6,180,10,2e-6,\n"
      "c,1,1,1e-4,1,0,60,180,0,nan,180,10,-inf,\n"
      "d,1e200,1,1e200,1,0,60,180,0,1e-6,180,10,2e-6,\n"
      "\"e,\"\"q\"\"\",1,1,1e-4,1,0,60,180,0,1e-6,180,10\n"
      "\"unterminated,1,1\n")
write("solve_csv", "missing_columns.csv", "id,tx_power_w,rss1_w\n1,1,1e-6\n")
write("solve_csv", "bom_crlf_quoted.csv", "\ufeff" + hdr.replace("\n", "\r\n") +
      "\"q\" , 1 ,1,1e-4,1,,,180,0,1e-6,180,10,2e-6,\r\n")

# ---- replay_csv: beacons.csv, a line "--", photodiode.csv -----------------------------------
beacons = ("time_s,station_id,heading_deg,disp_forward_m,disp_left_m,heading_std_deg,speed_mps,yaw_rate_deg_s,disp_std_m\n"
           "0.0,1,90,0,0,0.5,10,0,0.01\n0.0,2,90,0,0,0.5,10,0,0.01\n"
           "0.1,1,90,1.0,0,0.5,10,0,0.01\n0.1,2,90,1.0,0,0.5,10,0,0.01\n")
photo = ("time_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w\n"
         "0.05,1,0,2,0,1.2e-7\n0.05,1,0,2,1,1.1e-7\n0.1,1,0,2,0,1.3e-7\n")
write("replay_csv", "valid.txt", beacons + "--\n" + photo)
write("replay_csv", "required_columns_only.txt",
      "time_s,station_id,heading_deg,disp_forward_m,disp_left_m\n0,1,0,0,0\n0,2,359.9,0,0\n"
      "--\ntime_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w\n0,1,0,2,0,1e-7\n")
write("replay_csv", "bad_rows.txt",
      "time_s,station_id,heading_deg,disp_forward_m,disp_left_m\n0,7,90,0,0\n0,1,360,0,0\n"
      "nan,1,90,0,0\n0,1,90,inf,0\n0,-1,90,0,0\n0,4294967296,90,0,0\n0.1,2,90,\"1\",0\n"
      "--\ntime_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w\n0,1,0,2,0,nan\n"
      "0,1,0,2,0\n0,1,0,2,0,-1\n\"0,1\n")
write("replay_csv", "missing_header_column.txt", "time_s,station_id\n0,1\n--\n")

# ---- fleet_json ---------------------------------------------------------------------------
fleet = ('{"vehicles":[{"station_id":1,"length_m":4.5,"width_m":1.8,'
         '"emitters":[{"led_id":0,"power_w":1.0,"lambertian_order":4.82,"x_m":-2.25,"y_m":0.7,"boresight_deg":180.0},'
         '{"led_id":1,"power_w":1.0,"lambertian_order":4.82,"x_m":-2.25,"y_m":-0.7,"boresight_deg":180.0}],'
         '"detectors":[{"detector_id":0,"area_m2":3.97e-5,"gain":2.55,"noise_w":0.0,"fov_deg":70.0,'
         '"x_m":2.25,"y_m":0.0,"boresight_deg":0.0}]},'
         '{"station_id":2,"emitters":[],"detectors":[{"detector_id":0,"area_m2":1e-4,"fov_deg":90,'
         '"x_m":0,"y_m":0,"boresight_deg":-35}]}]}')
write("fleet_json", "valid.json", fleet)
write("fleet_json", "duplicate_station.json", '{"vehicles":[{"station_id":1,"emitters":[],"detectors":[]},'
      '{"station_id":1,"emitters":[],"detectors":[]}]}')
write("fleet_json", "bad_types.json", '{"vehicles":[{"station_id":-1,"emitters":{},"detectors":[1]},'
      '{"station_id":2.5,"emitters":[{"led_id":0,"power_w":"1"}],"detectors":[]}]}')
write("fleet_json", "overflowing_channel.json", '{"vehicles":[{"station_id":3,'
      '"emitters":[{"led_id":0,"power_w":1e200,"lambertian_order":1e200,"x_m":0,"y_m":0,"boresight_deg":1e300}],'
      '"detectors":[{"detector_id":0,"area_m2":1e200,"gain":1e-300,"fov_deg":90,"x_m":0,"y_m":0,"boresight_deg":0}]}]}')
write("fleet_json", "truncated.json", fleet[:97])

# ---- frame_matcher: ops (see frame_matcher_fuzz.cpp) -----------------------------------------
EMITTERS = [(0, 1.0, M, -2.25, 0.7, 180.0), (1, 1.0, M, -2.25, -0.7, 180.0)]


def beacon_fields(station, t, hdg, disp=(0.0, 0.0), disp_std=0.01, emitters=EMITTERS, odom=(0.0, 0.0, -1.0), epoch=0):
    out = (u8(0, station) + f64(t, hdg, 0.5, 10.0, 0.0, disp[0], disp[1], disp_std) + f64(*odom) + u8(epoch)
           + f64(4.5, 1.8) + u8(len(emitters)))
    for e in emitters:
        out += u8(e[0]) + f64(*e[1:])
    return out


def sample_fields(rx, det, tx, led, t, p):
    return u8(1, rx, det, tx, led) + f64(t, p)


def align(buf, n):
    while len(buf) % n:
        buf += b"\0"
    return buf


def beacon_cdr(station, t, hdg, emitters=EMITTERS):
    body = u32(station)
    # ... disp_std_m, odom east/north/variance (no odometer: -1), odom_epoch u32, length, width.
    body = align(body, 8) + f64(t, hdg, 0.5, 10.0, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, -1.0) + u32(0)
    body = align(body, 8) + f64(4.5, 1.8) + u32(len(emitters))
    for e in emitters:
        body = align(body, 4) + u32(e[0])
        body = align(body, 8) + f64(*e[1:])
    payload = b"\x00\x01\x00\x00" + body  # CDR little endian
    return u8(2) + struct.pack("<H", len(payload)) + payload


def sample_cdr(rx, det, tx, led, t, p):
    payload = b"\x00\x01\x00\x00" + u32(rx, det, tx, led) + f64(t, p)
    return u8(3) + struct.pack("<H", len(payload)) + payload


# Ego (station 1) at the origin turning on the spot 80 -> 100 deg; neighbour 2 ten metres east,
# heading 90 (east), its LEDs at (7.75, +-0.7) pointing back. Detector 0 sits on the ego's axis.
ops = b""
for i, t in enumerate((0.0, 0.1, 0.2)):
    h = 80.0 + 10.0 * i
    ops += beacon_fields(1, t, h) + beacon_fields(2, t, 90.0)
    ego_yaw = math.radians(90 - h)
    for led, y in ((0, 0.7), (1, -0.7)):
        ops += sample_fields(1, 0, 2, led, t, rss((7.75, y), math.pi, ego_yaw))
write("frame_matcher", "rotating_ego.bin", ops)
cdr = beacon_cdr(1, 0.0, 90.0, []) + beacon_cdr(2, 0.0, 90.0) + beacon_cdr(1, 0.1, 90.0, []) + beacon_cdr(2, 0.1, 90.0)
cdr += sample_cdr(1, 0, 2, 0, 0.05, rss((7.75, 0.7), math.pi, 0.0)) + sample_cdr(1, 0, 2, 1, 0.1, 1e-7)
write("frame_matcher", "cdr_payloads.bin", cdr)
bad = (beacon_fields(1, 0.0, 90.0) + beacon_fields(2, NAN, 90.0) + beacon_fields(2, 0.0, 360.0)
       + beacon_fields(2, 0.0, 90.0, (INF, 0.0), 0.01, [(0, -1.0, M, 0, 0, 180.0), (1, 1.0, NAN, 0, 0, INF)])
       + beacon_fields(2, 0.05, 90.0, (1e308, 1e308)) + beacon_fields(1, 0.1, 90.0, (1e308, 0.0))
       + beacon_fields(2, 0.1, 90.0, (1e308, 1e308))
       + sample_fields(1, 0, 2, 0, 0.05, NAN) + sample_fields(1, 0, 2, 0, 0.05, -1.0)
       + sample_fields(2, 0, 2, 0, 0.06, 1e-7) + sample_fields(1, 0, 1, 0, 0.07, 1e-7)
       + sample_fields(1, 0, 2, 3, 0.08, 1e-7) + sample_fields(1, 0, 2, 0, 0.09, 1e-7)
       + sample_fields(1, 0, 2, 0, 0.09, 1e-7) + sample_fields(1, 0, 2, 0, 0.01, 1e-7)
       + sample_cdr(1, 0, 2, 0, 0.12, 1e-7)[:9] + u8(2, 3, 0) + b"\x00\x02\x00\x00")
write("frame_matcher", "bad_fields.bin", bad)
# The neighbour driving east with its odometer, the beacon at 0.1 s lost; then odometers that
# are NaN, negative in variance, of another epoch, or beyond double's range.
odo = b""
for t, x in ((0.0, 0.0), (0.05, 1.0), (0.15, 3.0), (0.2, 4.0)):
    odo += beacon_fields(1, t, 90.0) + beacon_fields(2, t, 90.0, (1.0, 0.0), 0.01 if t else -1.0, EMITTERS,
                                                     (x, 0.0, 1e-4 * t), 1)
    odo += sample_fields(1, 0, 2, 0, t, rss((7.75 - x, 0.7), math.pi, 0.0))
odo += (beacon_fields(2, 0.25, 90.0, (1.0, 0.0), 0.01, EMITTERS, (NAN, 0.0, 1e-4), 1)
        + beacon_fields(2, 0.3, 90.0, (1.0, 0.0), 0.01, EMITTERS, (6.0, 0.0, -5.0), 1)
        + beacon_fields(2, 0.35, 90.0, (1.0, 0.0), 0.01, EMITTERS, (0.0, 0.0, 0.0), 2)
        + beacon_fields(2, 0.4, 90.0, (1.0, 0.0), 0.01, EMITTERS, (1e308, -1e308, 1e308), 2)
        + sample_fields(1, 0, 2, 0, 0.3, 1e-7) + sample_fields(1, 0, 2, 0, 0.38, 1e-7))
write("frame_matcher", "odometer_with_loss.bin", odo)

# ---- two_sample: flags, 4 channel numbers, [options], 6 measurement numbers, eps ------------
K = k_const()
v = (8.0, 1.5)
rx = f64(led_yaw, 0.0, rss(v, led_yaw, 0.0), led_yaw, 0.2, rss(v, led_yaw, 0.2), 0.0)
write("two_sample", "rx_rotation.bin", u8(0) + f64(K, M, 0.0, FOV) + rx)
write("two_sample", "tx_rotation.bin", u8(0) + f64(K, M, 0.0, FOV)
      + f64(led_yaw, 0.0, rss(v, led_yaw, 0.0), led_yaw - 0.2, 0.0, rss(v, led_yaw - 0.2, 0.0), 0.0))
write("two_sample", "both_rotation_emitter_detector.bin", u8(1) + f64(1.0, M, AREA * GAIN, 0.0)
      + f64(led_yaw, 0.0, rss(v, led_yaw, 0.0), led_yaw - 0.1, 0.15, rss(v, led_yaw - 0.1, 0.15), 0.0))
write("two_sample", "range_change_options.bin", u8(6) + f64(K, M, 0.0, FOV) + f64(1e-3, 0.01, 100.0)
      + u32(256) + u8(1) + f64(led_yaw, 0.0, rss(v, led_yaw, 0.0), led_yaw, 0.0, rss((9.0, 1.5), led_yaw, 0.0), 1.0))
write("two_sample", "non_finite.bin", u8(4) + f64(K, M, 0.0, FOV) + f64(NAN, 0.0, INF, led_yaw, -INF, 1e-308, NAN))

# ---- window_estimator (layout in window_estimator_fuzz.cpp) ---------------------------------
# Default sensors, three faces, two of the three default emitters; both vehicles east at 10 m/s,
# the neighbour's centre 12 m ahead: the readings are constant in time.
def window_seed(flags, n_obs, prior_sigma):
    out = u8(flags, 2, 1)
    for _vehicle in range(2):
        out += u8(11)
        for k in range(12):
            out += f64(0.0, 0.5, 0.0)  # yaw, forward, left (regular times)
    out += u8(n_obs)
    faces = (math.radians(-35), 0.0, math.radians(35))
    for k in range(n_obs):
        det, led = k % 3, (k // 3) % 2
        y = 0.7 * (led - 1)
        vec = (12.0 - 2.25 - 2.25, y)
        b = math.atan2(vec[1], vec[0])
        p = rss(vec, math.pi, faces[det]) if abs(b - faces[det]) < FOV else 0.0
        out += u8(det, led) + f64(p)
    out += f64(0.55, 0.0, prior_sigma, 0.005) + u8(1) + f64(12.0, 0.0, 0.0)
    return out


write("window_estimator", "three_faces.bin", window_seed(0, 48, 0.01))
write("window_estimator", "deployed_options_no_prior.bin", window_seed(2, 24, 0.0))
write("window_estimator", "non_finite.bin", u8(5, 0, 0) + f64(NAN, 1.0, INF, 0.0, 0.0, 0.0, 0.0)
      + f64(1.0, M, 0.0, 0.0, math.pi) + u8(1) + f64(0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0) + u8(0)
      + f64(0.0, 0.0, 0.0, 0.0) + u8(2) + f64(NAN, 1e-7, 0.0) + u8(0)
      + f64(0.0, INF, NAN, -1.0) + u8(1) + f64(INF, 0.0, 0.0))
