"""What a student receives (the manual's section 4): the IMU log, the start point and the
alignment time, and the task. Nothing that reveals the trajectory: no truth.csv, no run.json,
no final position, no scenario; the log is copied byte for byte.

    imu.txt     the run's log (imu.txt, or imu-NAME.txt with sensor errors, renamed)
    start.txt   start point, alignment time, start of navigation and log rate, with units,
                in Russian and English (``key = value  # meaning``)
    README.txt  the task with the manual's section and equation numbers, each equation named,
                in Russian and English
    algorithms.md, conventions.md  the project's docs/ of the same names, as they are (the
                equations written out; frames and signs)
"""

from pathlib import Path

from ins_sim.exceptions import InputError
from ins_sim.files import atomic, imu_log, outputs, packaged, runs
from ins_sim.files.bounded import open_error
from ins_sim.files.start_file import format_start
from ins_sim.inputs import run as run_input
from ins_sim.nav.navigator import alignment_samples

HANDOUT_FILES = ("imu.txt", "start.txt", "README.txt", "algorithms.md", "conventions.md")
DOCS = HANDOUT_FILES[3:]
"""The project's docs a hand-out carries as they are (docs/algorithms.md writes the equations
out, docs/conventions.md its frames and signs)."""

README_RU = """\
Компьютерный практикум «Определение траектории по показаниям инерциальных датчиков»
{variant_ru}
Файлы
  imu.txt    показания инерциальных датчиков (раздел 4.2 пособия): первая строка — заголовок,
             далее t (с), ω_z1, ω_z2, ω_z3 (°/с) — абсолютная угловая скорость, f_z1, f_z2, f_z3
             (м/с²) — удельная сила, в приборных осях; строка i — средние значения на [t_i, t_i+1].
  start.txt  точка старта, время начальной выставки, начало навигации, частота записи:
             строки «ключ = число» под комментариями «#» (lat_deg, lon_deg, alt_m, align_s,
             nav_start_s, rate_hz); `ins-sim navigate ПАПКА/` читает его сам.
  algorithms.md, conventions.md  уравнения метода, выписанные полностью, и системы координат,
             знаки углов (документация проекта, на английском).

Уравнения пособия (выписаны в algorithms.md: разделы «The Earth model», «Alignment»,
«The navigator, method manual»)
  2.1   нормальная сила тяжести g(φ, h);     2.3   углы ψ, θ, γ из матрицы ориентации L
  3.1   выставка: ũ = L(0) u_x, f̃ = L(0) f_x в покое;  3.2  вертикаль L·3 = f̃ / |f̃|
  3.3   Север L·2 по угловой скорости Земли; Восток L·1 = L·2 × L·3
  3.4, 3.5  уравнения Пуассона для A_z (приборные оси) и A_x (географические оси)
  3.6   угловая скорость Ω географических осей относительно Земли;  3.7  радиусы R_E, R_N
  3.12  шаг матрицы ориентации: A ← exp(hat(ω) Δt) A
  3.14  уравнение скорости (кориолисово ускорение, сила тяжести, удельная сила L^T f)
  3.15  производные широты, долготы и высоты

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
     Перед сдачей проверьте формат и охват файла: ins-sim check ПАПКА/ МОЯ_ТРАЕКТОРИЯ.txt
"""

README_EN = """\
Computer practicum "Determining a trajectory from inertial sensor readings"
{variant_en}
Files
  imu.txt    the inertial sensor readings (the manual's section 4.2): a header line, then t (s),
             the absolute angular rate omega_z1, omega_z2, omega_z3 (deg/s) and the specific force
             f_z1, f_z2, f_z3 (m/s^2) in instrument axes; line i holds the means over [t_i, t_i+1].
  start.txt  the start point, the alignment time, the start of navigation, the log's rate:
             "key = number" lines under "#" comments (lat_deg, lon_deg, alt_m, align_s,
             nav_start_s, rate_hz); `ins-sim navigate FOLDER/` reads it itself.
  algorithms.md, conventions.md  the method's equations written out, and the frames and the
             signs of the angles (the project's documentation).

The manual's equations (written out in algorithms.md: sections "The Earth model",
"Alignment", "The navigator, method manual")
  2.1   normal gravity g(phi, h);            2.3   the angles psi, theta, gamma from L
  3.1   alignment: u~ = L(0) u_x, f~ = L(0) f_x at rest;  3.2  the vertical L.3 = f~ / |f~|
  3.3   North L.2 from the Earth rate; East L.1 = L.2 x L.3
  3.4, 3.5  Poisson's equations of A_z (instrument axes) and A_x (geographic axes)
  3.6   the rate Omega of the geographic axes relative to the Earth;  3.7  the radii R_E, R_N
  3.12  the attitude matrix's step: A <- exp(hat(omega) dt) A
  3.14  the velocity equation (Coriolis, gravity, the specific force L^T f)
  3.15  the rates of latitude, longitude and height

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
     method (section 4). Before handing it in, check its format and coverage:
     ins-sim check FOLDER/ MY_TRAJECTORY.txt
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
        HANDOUT_FILES[1]: format_start(numbers),
        HANDOUT_FILES[2]: readme.encode("utf-8"),
        **{name: doc_bytes(name) for name in DOCS},
    }


def doc_bytes(name):
    """The bytes of the project's docs/NAME (files.packaged: shipped in the wheel)."""
    path = packaged.folder("docs") / name
    try:
        return path.read_bytes()
    except OSError as exc:
        raise open_error(path, exc) from None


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
