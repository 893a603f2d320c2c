"""The part of a ``navigate`` result that GNSS aiding adds (app.navigate): the filter run on the
run's input (nav.aided.navigate_aided), its files (filter.csv, updates.csv and with the
smoother nav-smoothed.csv and filter-smoothed.csv; docs/formats.md), the share of time each
error lies inside the filter's 3 sigma (scoring.inside_sigma), and the lines navigate prints.
"""

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ins_sim.files import tables
from ins_sim.inputs import run as run_input
from ins_sim.scoring import inside_sigma, nav_errors

UPDATE_COLUMNS = ("t_s", "nis", "dof", "gated", "kind")
"""Columns of updates.csv, one row per measurement update (kind last: text follows numbers)."""


def filter_decimals(columns):
    """Digits after the point of filter.csv's columns by their unit: 0.1 ms, 0.1 mm, 1 um/s,
    1e-7 arcmin, 1e-6 deg/h and 1e-9 m/s^2 (0.1 ug)."""
    by_unit = {"_s": 4, "_m": 4, "_mps": 6, "_arcmin": 7, "_dph": 6, "_mps2": 9}
    return {c: places for c in columns for suffix, places in by_unit.items() if c.endswith(suffix)}


@dataclass(frozen=True)
class AidedPart:
    """An aided navigation's filter output (nav.aided.AidedNavigation), the Aiding it ran with
    (inputs.aiding.Aiding), the filter's settings (nav.aided.FilterSettings.settings), the
    outages of its fixes (start_s, end_s) and, with truth, the share of time each error lies
    inside 3 sigma, filtered and smoothed (None without)."""

    filtered: object
    aiding: object
    filter_settings: dict
    outages: tuple
    shares: dict | None = None
    smoothed_shares: dict | None = None

    @property
    def filter_table(self):
        """filter.csv: the sigma grid's rows with the bias estimates and their sigmas, which
        the filter gives on the same grid (nav.aided.AidedNavigation)."""
        sigma, biases = self.filtered.sigma, self.filtered.biases
        if not np.array_equal(tables.time_keys(sigma["t_s"]), tables.time_keys(biases["t_s"])):
            raise ValueError("the filter's sigmas and biases are not on one grid")
        extra = biases.drop(columns="t_s").reset_index(drop=True)
        return pd.concat([sigma.reset_index(drop=True), extra], axis=1)

    @property
    def updates_table(self):
        """updates.csv: one row per measurement update in time order (UPDATE_COLUMNS)."""
        table = self.filtered.updates[list(UPDATE_COLUMNS)].copy()
        table["gated"] = table["gated"].astype(bool)
        table["dof"] = table["dof"].astype(np.int64)
        return table

    def counts(self):
        """{kind: {"updates": n, "gated": n}} of the updates."""
        updates = self.filtered.updates
        out = {}
        for kind in sorted(set(updates["kind"].astype(str))):
            rows = updates["kind"].astype(str) == kind
            out[kind] = {
                "updates": int(rows.sum()),
                "gated": int(updates.loc[rows, "gated"].astype(bool).sum()),
            }
        return out

    def rejected_fix_t_s(self):
        """The times of the GNSS fixes the gate rejected, s."""
        updates = self.filtered.updates
        rows = (updates["kind"].astype(str) == "gnss") & updates["gated"].astype(bool)
        return updates.loc[rows, "t_s"].to_numpy(dtype=float)

    def record(self):
        """What the filter ran with (result.json's ``aided``): the Aiding's record and the
        filter's settings."""
        return {**self.aiding.record(), "filter": self.filter_settings}

    def summary(self):
        """summary.json's ``aided`` record: ``record``, the updates and the outages."""
        document = {
            **self.record(),
            "updates": self.counts(),
            "outages_s": [list(o) for o in self.outages],
        }
        if self.shares is not None:
            document["inside_3sigma"] = self.shares
        if self.smoothed_shares is not None:
            document["smoothed_inside_3sigma"] = self.smoothed_shares
        return document

    def setting_lines(self, full_path=True):
        """What navigate prints of the filter's input and updates (the GNSS file by its path,
        or with ``full_path`` False by its name, as the report shows it)."""
        a = self.aiding
        counts = self.counts()
        used = ", ".join(
            f"{kind} {c['updates']} ({c['gated']} gated)" for kind, c in counts.items()
        )
        shown = a.gnss_path if full_path else a.gnss_path.name
        lines = [
            f"aided by {shown} ({len(a.fixes)} fixes; noise from {a.gnss_source}: sigma "
            f"{a.sigma_m[0]:g} m horizontal, {a.sigma_m[1]:g} m vertical, {a.vel_sigma_mps:g} m/s; "
            f"lever arm {', '.join(f'{x:g}' for x in a.lever_arm_m)} m, latency "
            f"{a.latency_s:g} s); IMU model {a.model_source}",
            f"updates: {used or 'none'}; outages (gaps over {inside_sigma.OUTAGE_FACTOR:g} fix "
            f"intervals): " + (", ".join(f"{s:.1f}-{e:.1f} s" for s, e in self.outages) or "none"),
        ]
        if a.unmodelled:
            lines.append(
                "note: the receiver's record has errors the filter does not model: "
                + ", ".join(a.unmodelled)
            )
        return lines

    def share_lines(self):
        """The shares of time inside 3 sigma, filtered and smoothed (none without truth), and
        a note naming those under inside_sigma.LOW_SHARE."""
        lines, low = [], []
        for label, shares in (("filter", self.shares), ("smoother", self.smoothed_shares)):
            if shares:
                lines.append(share_line(label, shares))
                low += [
                    f"{label} {c.rsplit('_', 1)[0]}"
                    for c, v in shares.items()
                    if v is not None and v < inside_sigma.LOW_SHARE
                ]
        if low:
            lines.append(
                f"note: under {100.0 * inside_sigma.LOW_SHARE:g} % of the time inside "
                f"{inside_sigma.K_SIGMA:g} sigma ({', '.join(low)}): the filter is more confident "
                "than its errors (a model that does not match the log or the fixes?)"
            )
        return lines


def share_line(label, shares):
    """'share of time inside 3 sigma of the filter: north 99.9 %, ...' of inside_shares."""
    parts = [
        f"{column.rsplit('_', 1)[0]} {'-' if v is None else f'{100.0 * v:.1f} %'}"
        for column, v in shares.items()
    ]
    return f"share of time inside {inside_sigma.K_SIGMA:g} sigma of the {label}: " + ", ".join(
        parts
    )


def run_filter(inp, log, truth, config, aiding, smooth):
    """(nav.aided.AidedNavigation, nav.aided.FilterSettings) of the input's log with what the
    input fixes (start point, alignment time, rate, increments, truth, the altimeter of a baro
    mode) and the Aiding's fixes, noise and IMU model."""
    from ins_sim.nav.aided import FilterSettings, navigate_aided

    if config.align_s is None:
        config = config.with_align_s(inp.align_s)
    settings = FilterSettings(errors=aiding.errors, gnss=aiding.noise(), smooth=bool(smooth))
    return (
        navigate_aided(
            log,
            inp.start,
            config,
            aiding.fixes,
            settings,
            rate_hz=inp.rate_hz,
            where=inp.imu_path,
            altimeter_m=run_input.altimeter_heights(inp, log, truth, config),
            truth=truth,
            increments=inp.increments,
        ),
        settings,
    )


def aided_part(filtered, aiding, settings, truth, scored):
    """The AidedPart of a filter's output run with ``settings`` (nav.aided.FilterSettings);
    with truth (``scored``, nav_errors.Scored of the filtered navigation) the shares inside 3
    sigma of the filtered and the smoothed trajectory."""
    outages = tuple(inside_sigma.outages(aiding.fixes["t_s"].to_numpy()))
    if scored is None:
        return AidedPart(filtered, aiding, settings.settings(), outages)
    shares = inside_sigma.inside_shares(scored.errors, filtered.sigma)
    smoothed_shares = None
    if filtered.smoothed is not None and filtered.smoothed_sigma is not None:
        smoothed_errors = nav_errors.errors(truth, filtered.smoothed.frame)
        smoothed_shares = inside_sigma.inside_shares(smoothed_errors, filtered.smoothed_sigma)
    return AidedPart(filtered, aiding, settings.settings(), outages, shares, smoothed_shares)
