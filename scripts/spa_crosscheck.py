#!/usr/bin/python3
"""Cross-check of aotrack's SPA sun positions against an independent ephemeris (astropy/ERFA).

Reads a CSV on stdin, one row per sample, with the header

    utc_iso,lat_deg,lon_deg,alt_m,delta_t_s,zenith_airless_deg,azimuth_deg

where utc_iso is the instant (UTC, "YYYY-MM-DDThh:mm:ss[.f]", no zone suffix), lat/lon/alt the
observer (geodetic, east positive, metres above the ellipsoid), delta_t_s the TT - UT1 our SPA
was given, and the last two columns our SPA's airless topocentric zenith and its azimuth (from
north, eastward). Prints the max and median absolute differences and exits non-zero when

    max |zenith diff|  > 0.01 deg, or
    any |azimuth diff| > 0.01 deg / max(sin zenith, 0.01)   (azimuth is ill-conditioned at the
                                                             zenith; the clip caps it at 1 deg).

Exit status: 0 pass, 1 ephemerides disagree, 2 bad input or time-scale setup.

Time scales. Our rows assume UT1 = UTC (delta UT1 = 0) and TT = UT1 + delta_t_s. Left to itself,
astropy would take TT from its leap-second table (TT - UTC = TAI - UTC + 32.184 s) and UT1 from
its IERS tables, i.e. its own Delta T, which differs from ours by up to tens of seconds (0.004 deg
of hour angle per second). To compare the ephemerides and not two Delta T models, the script
imposes our time scales on astropy: obstime is given on the TT scale as UT + delta_t_s, and
astropy's UT1 - UTC is set (iteratively, to 1 microsecond) so that its UT1 is exactly our UT. The
figures astropy would have used by itself (its TT - UTC with delta UT1 = 0) are printed for
information only. Polar motion comes from astropy's bundled IERS-B table (its 50-year mean
outside it); it moves the sun by < 0.0002 deg.

Offline: no IERS or leap-second downloads; astropy uses its bundled and the system's tables.
The last line of output is machine-readable: "RESULT n=... status=PASS|FAIL".
"""

import csv
import datetime
import sys
import warnings

import numpy as np

from astropy.utils import iers
from astropy.utils.data import conf as data_conf

data_conf.allow_internet = False
iers.conf.auto_download = False
iers.conf.auto_max_age = None
iers.conf.iers_degraded_accuracy = "warn"

import astropy.units as u  # noqa: E402
from astropy.coordinates import AltAz, EarthLocation, get_body  # noqa: E402
from astropy.time import Time  # noqa: E402

ZENITH_TOL_DEG = 0.01
AZIMUTH_TOL_DEG = 0.01
MIN_SIN_ZENITH = 0.01
COLUMNS = ("utc_iso", "lat_deg", "lon_deg", "alt_m", "delta_t_s", "zenith_airless_deg",
           "azimuth_deg")
UNIX_EPOCH_JD = 2440587.5


def read_rows(stream):
    reader = csv.DictReader(stream)
    missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
    if missing:
        raise ValueError(f"missing columns: {', '.join(missing)}")
    rows = list(reader)
    if not rows:
        raise ValueError("no rows")
    return rows


def split_jd(iso_strings):
    """Julian day of each UTC instant as (whole days, day fraction), by calendar arithmetic
    (2440587.5 + POSIX seconds / 86400), exactly as the C++ side computes its jd_ut."""
    epoch = datetime.datetime(1970, 1, 1)
    days = np.empty(len(iso_strings))
    frac = np.empty(len(iso_strings))
    for i, s in enumerate(iso_strings):
        delta = datetime.datetime.fromisoformat(s) - epoch
        days[i] = UNIX_EPOCH_JD + delta.days
        frac[i] = (delta.seconds + delta.microseconds * 1e-6) / 86400.0
    return days, frac


def time_with_our_scales(jd1, jd2, delta_t_s):
    """A Time whose TT is jd + delta_t_s / 86400 and whose UT1 is jd (jd = jd1 + jd2)."""
    dut1 = np.zeros_like(jd1)
    for _ in range(5):
        t = Time(jd1, jd2 + delta_t_s / 86400.0, format="jd", scale="tt")
        t.delta_ut1_utc = dut1
        ut1 = t.ut1
        err_s = ((ut1.jd1 - jd1) + (ut1.jd2 - jd2)) * 86400.0
        if np.max(np.abs(err_s)) < 1e-6:
            return t
        dut1 = dut1 - err_s
    raise RuntimeError(f"could not impose UT1: residual {np.max(np.abs(err_s)):.3g} s")


def astropy_default_delta_t(jd1, jd2):
    """TT - UTC (= Delta T with delta UT1 = 0) from astropy's own leap-second table."""
    t = Time(jd1, jd2, format="jd", scale="utc")
    tt = t.tt
    return ((tt.jd1 - jd1) + (tt.jd2 - jd2)) * 86400.0


def main():
    try:
        rows = read_rows(sys.stdin)
        iso = [r["utc_iso"] for r in rows]
        lat = np.array([float(r["lat_deg"]) for r in rows])
        lon = np.array([float(r["lon_deg"]) for r in rows])
        alt = np.array([float(r["alt_m"]) for r in rows])
        delta_t = np.array([float(r["delta_t_s"]) for r in rows])
        our_zenith = np.array([float(r["zenith_airless_deg"]) for r in rows])
        our_azimuth = np.array([float(r["azimuth_deg"]) for r in rows])
        jd1, jd2 = split_jd(iso)
    except (ValueError, KeyError) as e:
        print(f"spa_crosscheck: bad input: {e}", file=sys.stderr)
        print("RESULT n=0 status=FAIL")
        return 2

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            t = time_with_our_scales(jd1, jd2, delta_t)
        except RuntimeError as e:
            print(f"spa_crosscheck: {e}", file=sys.stderr)
            print("RESULT n=0 status=FAIL")
            return 2
        loc = EarthLocation.from_geodetic(lon * u.deg, lat * u.deg, alt * u.m)
        sun = get_body("sun", t, location=loc)
        altaz = sun.transform_to(AltAz(obstime=t, location=loc, pressure=0 * u.hPa))
        ref_zenith = 90.0 - altaz.alt.to_value(u.deg)
        ref_azimuth = altaz.az.to_value(u.deg)
        native_dt = astropy_default_delta_t(jd1, jd2)
    for msg in sorted({str(w.message).split(".")[0][:100] for w in caught}):
        print(f"spa_crosscheck: astropy warned: {msg}", file=sys.stderr)

    dz = np.abs(our_zenith - ref_zenith)
    daz = np.abs((our_azimuth - ref_azimuth + 180.0) % 360.0 - 180.0)
    az_tol = AZIMUTH_TOL_DEG / np.maximum(np.sin(np.radians(ref_zenith)), MIN_SIN_ZENITH)
    az_ratio = daz / az_tol
    zen_ok = dz.max() <= ZENITH_TOL_DEG
    az_ok = az_ratio.max() <= 1.0

    n = len(rows)
    print(f"samples: {n}")
    print(f"zenith  |diff| deg: max {dz.max():.3e}  median {np.median(dz):.3e}  "
          f"(tolerance {ZENITH_TOL_DEG})")
    print(f"azimuth |diff| deg: max {daz.max():.3e}  median {np.median(daz):.3e}  "
          f"max diff/tolerance {az_ratio.max():.3f}")
    dt_gap = delta_t - native_dt
    print(f"delta T given (ours, imposed on astropy): {delta_t.min():.2f} .. {delta_t.max():.2f} "
          f"s; astropy's own TT-UTC would differ by {dt_gap.min():+.2f} .. {dt_gap.max():+.2f} s")
    for i in np.argsort(-np.maximum(dz / ZENITH_TOL_DEG, az_ratio))[:3]:
        print(f"  worst: {iso[i]} lat {lat[i]:.4f} lon {lon[i]:.4f} alt {alt[i]:.0f}: zenith ours "
              f"{our_zenith[i]:.6f} astropy {ref_zenith[i]:.6f}; azimuth ours {our_azimuth[i]:.6f} "
              f"astropy {ref_azimuth[i]:.6f}")
    status = "PASS" if zen_ok and az_ok else "FAIL"
    print(f"RESULT n={n} max_zenith_diff_deg={dz.max():.3e} median_zenith_diff_deg="
          f"{np.median(dz):.3e} max_azimuth_diff_deg={daz.max():.3e} median_azimuth_diff_deg="
          f"{np.median(daz):.3e} status={status}")
    return 0 if status == "PASS" else 1


if __name__ == "__main__":
    sys.exit(main())
