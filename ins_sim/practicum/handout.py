"""What a student receives (the manual's section 4): the IMU log, the start point and the
alignment time, and the task. Nothing that reveals the trajectory: no truth.csv, no run.json,
no final position, no scenario; the log is copied byte for byte.

    imu.txt     the run's log (imu.txt, or imu-NAME.txt with sensor errors, renamed)
    start.txt   start point, alignment time, start of navigation and log rate, with units,
                in Russian and English (``key = value  # meaning``)
    README.txt  the task with the manual's section and equation numbers, in Russian and English
"""

from pathlib import Path

from ins_sim.exceptions import InputError
from ins_sim.files import atomic, imu_log, outputs, runs
from ins_sim.files.bounded import open_error
from ins_sim.inputs import run as run_input
from ins_sim.nav.navigator import alignment_samples

HANDOUT_FILES = ("imu.txt", "start.txt", "README.txt")

README_RU = """\
Компьютерный практикум «Определение траектории по показаниям инерциальных датчиков»
{variant_ru}
Файлы
  imu.txt    показания инерциальных датчиков (раздел 4.2 пособия): первая строка — заголовок,
             далее t (с), ω_z1, ω_z2, ω_z3 (°/с) — абсолютная угловая скорость, f_z1, f_z2, f_z3
             (м/с²) — удельная сила, в приборных осях; строка i — средние значения на [t_i, t_i+1].
  start.txt  точка старта, время начальной выставки, начало навигации, частота записи.

Задание
  1. Начальная выставка (раздел 3.2, формулы 3.1–3.3) по первым {align_s:g} с записи, пока самолёт
     неподвижен. Если показания содержат погрешности, второй столбец L(0) по формуле 3.3
     ортогонален третьему лишь приближённо: вычтите из него проекцию на третий и нормируйте.
  2. Счисление ориентации (раздел 3.3, формулы 3.4–3.12), интегрирование уравнений движения
     (раздел 3.4, формулы 3.14, 3.15) методом Эйлера (приложение Б), модель Земли и силы тяжести
     раздела 2 (формула 2.1 или нормальная сила тяжести WGS-84).
  3. Сдайте траекторию текстовым файлом: по строке на момент записи (все моменты
     от t = {nav_start_s:.2f} с до конца записи или их часть), столбцы через пробел,
     табуляцию или запятую, первая строка может быть заголовком:
       t (с), широта φ (°), долгота λ (°), высота h над эллипсоидом (м)
     и, по желанию, ещё V_E, V_N, V_U (м/с), ψ, θ, γ (°; курс ψ отсчитывается к Западу, раздел 2).
     Первая строка навигации — точка старта в момент t = {nav_start_s:.2f} с.
  4. Траекторию сравнят с исходной траекторией полёта и с решением по методу пособия (раздел 4).
"""

README_EN = """\
Computer practicum "Determining a trajectory from inertial sensor readings"
{variant_en}
Files
  imu.txt    the inertial sensor readings (the manual's section 4.2): a header line, then t (s),
             the absolute angular rate omega_z1, omega_z2, omega_z3 (deg/s) and the specific force
             f_z1, f_z2, f_z3 (m/s^2) in instrument axes; line i holds the means over [t_i, t_i+1].
  start.txt  the start point, the alignment time, the start of navigation, the log's rate.

Task
  1. Initial alignment (section 3.2, eqs. 3.1-3.3) on the first {align_s:g} s of the log, while the
     aircraft stands still. When the readings hold sensor errors the second column of L(0) from
     eq. 3.3 is only nearly orthogonal to the third: remove its component along the third and
     normalise it.
  2. Attitude (section 3.3, eqs. 3.4-3.12) and the equations of motion (section 3.4, eqs. 3.14,
     3.15) by Euler's method (appendix B), with the Earth and gravity of section 2 (eq. 2.1 or
     WGS-84 normal gravity).
  3. Hand in the trajectory as a text file: one row per sample time of the log (all of them from
     t = {nav_start_s:.2f} s to the end of the log, or some of them), columns separated by blanks,
     tabs or commas, the first line may be a header:
       t (s), latitude phi (deg), longitude lambda (deg), height h above the ellipsoid (m)
     and, if you wish, then V_E, V_N, V_U (m/s), psi, theta, gamma (deg; the heading psi counted
     toward West, section 2). The first row of navigation is the start point at
     t = {nav_start_s:.2f} s.
  4. The trajectory is compared with the flown trajectory and with a solution by the manual's
     method (section 4).
"""

START_TEXT = """\
# Точка старта и начальная выставка / Start point and initial alignment
# широта φ0, ° / latitude phi0, deg (geodetic, WGS-84)
lat_deg = {lat_deg:.10f}
# долгота λ0, ° / longitude lambda0, deg
lon_deg = {lon_deg:.10f}
# высота h0 над эллипсоидом WGS-84, м / height h0 above the WGS-84 ellipsoid, m
alt_m = {alt_m:.4f}
# время выставки, с (первые с записи) / alignment time, s (the first seconds of the log)
align_s = {align_s:g}
# начало навигации (конец выставки), с / navigation starts (the alignment ends), s
nav_start_s = {nav_start_s:.4f}
# частота записи, Гц / the log's rate, Hz
rate_hz = {rate_hz:g}
"""


def log_name(imu):
    """The file name of a run's log: imu.txt for None, imu-NAME.txt for NAME, a name ending in
    .txt as given."""
    if imu is None:
        return runs.IMU_NAME
    return imu if imu.endswith(".txt") else runs.corrupted_name(imu)


def handout_files(run_dir, imu=None, variant=None):
    """{file name: bytes} of the hand-out of a run's log.

    Parameters
    ----------
    run_dir : str or Path
        A run directory (its run.json gives the start point and alignment time).
    imu : str or None
        The log to hand out: None for imu.txt, NAME for imu-NAME.txt (or a file name ending
        in .txt).
    variant : str or None
        The variant's name, stated in README.txt (a class's hand-outs).

    Returns
    -------
    dict
        imu.txt (the log's bytes), start.txt and README.txt.
    """
    run_dir = Path(run_dir)
    if not (run_dir / runs.SETTINGS_NAME).is_file():
        raise InputError(
            run_dir, f"no {runs.SETTINGS_NAME}: a hand-out needs the run's start point"
        )
    inp = run_input.resolve(run_dir, imu=log_name(imu))
    log = imu_log.read_log(inp.imu_path, rate_hz=inp.rate_hz)
    n_align = alignment_samples(inp.align_s, inp.rate_hz)
    if len(log) < n_align + 2:
        raise InputError(inp.imu_path, f"holds no navigation after {inp.align_s:g} s of alignment")
    try:
        log_bytes = inp.imu_path.read_bytes()
    except OSError as exc:
        raise open_error(inp.imu_path, exc) from None
    numbers = {
        "lat_deg": inp.start.lat_deg,
        "lon_deg": inp.start.lon_deg,
        "alt_m": inp.start.alt_m,
        "align_s": inp.align_s,
        "nav_start_s": float(log.t_s[n_align]),
        "rate_hz": inp.rate_hz,
    }
    named = {
        "variant_ru": f"Вариант {variant}\n" if variant else "",
        "variant_en": f"Variant {variant}\n" if variant else "",
    }
    readme = README_RU.format(**numbers, **named) + "\n" + README_EN.format(**numbers, **named)
    return {
        HANDOUT_FILES[0]: log_bytes,
        HANDOUT_FILES[1]: START_TEXT.format(**numbers).encode("utf-8"),
        HANDOUT_FILES[2]: readme.encode("utf-8"),
    }


def is_handout_dir(path):
    """True for a hand-out folder written before manifests (files.outputs): its start.txt."""
    return (Path(path) / HANDOUT_FILES[1]).is_file()


def write_handout(run_dir, out, imu=None, force=False):
    """Write the hand-out files (handout_files) into the folder ``out`` by the rule of output
    folders (files.outputs: what else the folder holds is kept; a file of someone else's
    where a hand-out file goes is replaced only with ``force``; the run's own files never).
    Returns (the paths written, the entries of ``out`` kept)."""
    run_dir, out = Path(run_dir), Path(out)
    inputs = [run_dir / log_name(imu), run_dir / runs.SETTINGS_NAME]
    with outputs.folder(
        out, "handout", force=force, inputs=inputs, earlier=is_handout_dir, planned=HANDOUT_FILES
    ) as (tmp, written):
        files = handout_files(run_dir, imu)
        atomic.write_files({tmp / name: data for name, data in files.items()})
    return [out / name for name in files], written.kept
