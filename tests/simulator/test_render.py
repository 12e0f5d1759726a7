"""Pictures: equally scaled axes, titles that say what flew where, legends, a wide GIF."""

import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from simulator import render
from simulator.config import SimConfig
from simulator.loading import load_controller
from simulator.maps import load_map
from simulator.output import report
from simulator.trial import run_trials
from tests.simulator.conftest import controller_path


@pytest.fixture(scope="module")
def flight():
    """A short hand-coded flight on map3, traced."""
    world, config = load_map("map3"), SimConfig(time=3.0, vehicles=6)
    controller = load_controller("handcoded")
    trace = render.Trace()
    results = run_trials(controller, world, config, 7, 1, trace)
    return trace.arrays(), world, config, report(results, controller, world, config)


def test_the_axes_are_equally_scaled(flight):
    trace, world, _, _ = flight
    _, ax = render._axes(world, trace["position"][:, 0])
    spans = [np.ptp(limits) for limits in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    assert spans == pytest.approx([spans[0]] * 3)  # a sphere stays round
    assert ax.get_box_aspect() == pytest.approx(ax.get_box_aspect()[0] * np.ones(3))


def test_the_title_names_controller_map_seed_and_fitness(flight):
    obj = flight[3] | {"controller": "/some/where/ind-000042.py"}
    fitness = obj["trials"][0]["fitness"]
    assert render._title(obj) == f"ind-000042.py on map3: trial seed 7, fitness {fitness:,.1f}"


def test_a_gif_frame_shows_the_time_in_time_units():
    assert render.frame_title("x", 40, 0.05) == "x\nt = 2.0"


def legend_labels(figure):
    return [text.get_text() for text in figure.axes[0].get_legend().get_texts()]


def test_the_png_has_a_legend_for_flying_and_crashed_vehicles(flight):
    trace, world, _, obj = flight
    crashed = int((~trace["alive"][-1, 0]).sum())
    figure = render.png_figure(trace, world, render._title(obj))
    # nobody outside the view; map3 has targets, none moving, no recon region
    assert legend_labels(figure) == [f"flying ({6 - crashed})", f"crashed ({crashed})", "target"]
    png = render.render_png(trace, world, render._title(obj))
    assert Image.open(io.BytesIO(png)).size == (800, 720)


@pytest.fixture(scope="module")
def recon_flight():
    """A short flight of the recon hand-coded controller on recon-square, traced."""
    world, config = load_map("recon-square"), SimConfig(time=6.0, vehicles=6)
    controller, trace = load_controller("handcoded-recon"), render.Trace()
    results = run_trials(controller, world, config, 0, 2, trace)
    return trace.arrays(), world, config, report(results, controller, world, config)


def test_a_recon_picture_shows_its_region_and_cells_and_no_target(recon_flight):
    trace, world, _, obj = recon_flight
    coverage = obj["trials"][0]["coverage"]
    seen = round(coverage * world.mission.region.cells)
    assert 0 < seen < world.mission.region.cells  # a flight too short to see every cell
    figure = render.png_figure(trace, world, render._title(obj))
    labels = legend_labels(figure)
    assert "target" not in labels and "target's path" not in labels
    assert labels[2:] == ["recon region", f"cells seen ({seen})",
                          f"cells unseen ({world.mission.region.cells - seen})"]  # fmt: skip
    assert figure.axes[0].get_title().endswith(f", coverage {100 * coverage:.1f}%")


def test_the_cells_seen_by_a_step_are_those_seen_until_then(recon_flight):
    trace, world, _, obj = recon_flight
    first, last = render.seen_by(trace, 0), render.seen_by(trace, -1)
    assert not first.any()  # nothing seen before the first step
    assert last.mean() == pytest.approx(obj["trials"][0]["coverage"])
    halfway = render.seen_by(trace, len(trace["step"]) // 2)
    assert (halfway <= last).all() and halfway.sum() < last.sum()


def test_a_moving_target_s_path_is_in_the_legend():
    world = load_map("tracking-circle")
    labels = [h.get_label() for h in render.legend_handles(world, render.Counts(0, 20), ">")]
    assert labels == ["flying (20)", "crashed (0)", "target", "target's path"]


@pytest.mark.slow  # a whole GIF drawn: about 9 s
def test_the_gif_is_at_least_800_pixels_wide(flight):
    trace, world, config, obj = flight
    gif = Image.open(io.BytesIO(render.animate_gif(trace, world, config, render._title(obj))))
    assert gif.format == "GIF" and gif.size[0] >= 800
    assert gif.n_frames == min(render.MAX_FRAMES, len(trace["step"]))


def test_the_view_fits_the_map_whatever_a_vehicle_does():
    world = load_map("map3")
    lo, hi = render.view_box(world)
    points = np.vstack([world.targets, world.start])
    assert (points >= lo).all() and (points <= hi).all()
    assert np.ptp([lo[0], hi[0]]) < 100  # map3 spans about 35: a vehicle at 200 is not in it
    far = np.array([[200.0, 0, 0], [0.0, 1, 2]])
    shown = render.inside_view(far, (lo, hi))
    assert shown[0, 0] == hi[0] and (shown[1] == far[1]).all()  # at the edge; the other as is


def _flight_away():
    """Vehicles that keep their start headings for 100 time units, traced: most leave."""
    world, config = load_map("map3"), SimConfig(time=100.0, vehicles=4)
    trace = render.Trace()
    controller = load_controller(controller_path("keep_velocity"))
    results = run_trials(controller, world, config, 3, 1, trace)
    return trace.arrays(), world, config, report(results, controller, world, config)


def test_a_vehicle_outside_the_view_is_counted_in_the_legend():
    trace, world, config, obj = _flight_away()
    labels = legend_labels(render.png_figure(trace, world, render._title(obj)))
    pos = trace["position"][-1, 0]
    expected = int(render._outside(pos, render.inside_view(pos, render.view_box(world))).sum())
    assert expected > 0 and labels[-1] == f"outside the view, at its edge ({expected})"


@pytest.mark.slow  # a whole GIF drawn: about 9 s
def test_the_gif_keeps_the_crashes_red(flight):
    trace, world, config, obj = flight
    crashed = ~trace["alive"][-1, 0]
    assert crashed.any()  # the fixture's flight crashes some
    gif = Image.open(io.BytesIO(render.animate_gif(trace, world, config, render._title(obj))))
    gif.seek(gif.n_frames - 1)
    pixels = np.asarray(gif.convert("RGB")).reshape(-1, 3)
    assert ((pixels == (255, 0, 0)).all(axis=1)).any()  # the palette kept pure red


ROLE_1 = (0, 100, 0)  # darkgreen: role 1's flying marker (render.ROLE_FLYING)


@pytest.fixture(scope="module")
def roles_flight(tmp_path_factory):
    """A short flight of a two-role module (the same tree twice, so nobody differs but
    by colour), traced, with the roles 4/2."""
    from converter import convert_text

    path = tmp_path_factory.mktemp("roles") / "two.py"
    path.write_text(convert_text("Tree 0:\ngetTargetPosition\nTree 1:\ngetTargetPosition\n"))
    world, config = load_map("baseline"), SimConfig(time=3.0, vehicles=6, roles=(4, 2))
    controller, trace = load_controller(path), render.Trace()
    results = run_trials(controller, world, config, 7, 1, trace)
    return trace.arrays(), world, config, report(results, controller, world, config)


def test_a_swarm_of_roles_is_coloured_and_counted_by_role(roles_flight):
    trace, world, config, obj = roles_flight
    files = dict(render.pictures(trace, world, config, obj, {"png": "a.png"}))
    flying = trace["alive"][-1, 0]
    labels = legend_labels(render.png_figure(trace, world, "", config.vehicle_roles()))
    assert labels[:2] == [f"role 0, flying ({flying[:4].sum()})",
                          f"role 1, flying ({flying[4:].sum()})"]  # fmt: skip
    pixels = np.asarray(Image.open(io.BytesIO(files["a.png"])).convert("RGB")).reshape(-1, 3)
    plain = render.render_png(trace, world, "one colour")  # the same flight, without roles
    before = np.asarray(Image.open(io.BytesIO(plain)).convert("RGB")).reshape(-1, 3)
    has = lambda px, rgb: bool((px == rgb).all(axis=1).any())  # noqa: E731
    assert has(pixels, ROLE_1) and not has(before, ROLE_1)


@pytest.mark.parametrize(
    ("alive", "fates", "flying", "crashed", "struck", "intercepted"),
    [
        ([True, False], None, [True, False], [False, True], None, None),  # one swarm
        ([True, False, False, False], ["flying", "struck", "intercepted", "crashed"],
         [True, False, False, False], [False, False, False, True], [False, True, False, False],
         [False, False, True, False]),
        # the trial's end: the retired guard flew to it, and a strike before stays a strike
        ([False, False], ["flying", "struck"], [True, False], [False, False], [False, True],
         [False, False]),
        # before its strike a raider is flying, whatever its fate
        ([True, True], ["struck", "intercepted"], [True, True], [False, False],
         [False, False], [False, False]),
    ],
)  # fmt: skip
def test_how_each_vehicle_stands_at_a_record(alive, fates, flying, crashed, struck, intercepted):
    ends = render.ends_of(np.array(alive), fates)
    assert ends.flying.tolist() == flying and ends.crashed.tolist() == crashed
    if fates is None:
        assert ends.left == {}
    else:
        assert ends.left["struck"].tolist() == struck
        assert ends.left["intercepted"].tolist() == intercepted


def test_a_guard_picture_names_the_teams_and_marks_strikes_and_interceptions():
    world = load_map("guard")
    config = SimConfig(roles=(10, 10), role_max_speed=(2.5, 2.0), role_sensor_radius=(8.0, 12.0))
    controller, trace = load_controller("handcoded-guard"), render.Trace()
    results = run_trials(controller, world, config, 0, 1, trace)
    obj = report(results, controller, world, config)
    fates = obj["trials"][0]["fates"]
    files = dict(render.pictures(trace.arrays(), world, config, obj, {"png": "a.png"}))
    assert Image.open(io.BytesIO(files["a.png"])).size == (800, 720)
    figure = render.png_figure(trace.arrays(), world, "", config.vehicle_roles(), fates)
    labels = legend_labels(figure)
    struck, caught = fates.count("struck"), fates.count("intercepted")
    assert struck + caught == 10 and struck and caught  # every raider gone, both ways
    assert labels[:2] == ["raiders, flying (0)", f"guards, flying ({fates.count('flying')})"]
    assert f"struck ({struck})" in labels and f"intercepted ({caught})" in labels
    assert f"crashed ({fates.count('crashed')})" in labels
    assert (obj["trials"][0]["strikes"], obj["trials"][0]["interceptions"]) == (struck, caught)


FORM = "expected DISPLAY as [host]:N[.S] (:0, localhost:10.0); try --render"
SILENT = "expected an X server there, but none answers; try --render"


@pytest.mark.parametrize(
    ("display", "message"),
    [
        # pybullet ended the process itself, with its banner and no word of ours
        ("!!garbage", f"cannot open the display '!!garbage': {FORM}"),
        ("garbage", f"cannot open the display 'garbage': {FORM}"),
        (":0.x", f"cannot open the display ':0.x': {FORM}"),
        ("", "expected a display (DISPLAY is not set); try --render"),
        (":987", f"cannot open the display ':987': {SILENT}"),  # no X server of that number
        ("unix/:987", f"cannot open the display 'unix/:987': {SILENT}"),
        ("localhost:70000", f"cannot open the display 'localhost:70000': {SILENT}"),  # no port
    ],
)
@pytest.mark.default_cases(2)
def test_gui_without_a_display_it_can_open_says_so_in_one_line(display, message):
    """The real program, as pybullet's window would end it: one line, exit 1."""
    simulate = str(Path(sys.executable).parent / "simulate")
    done = subprocess.run(
        [simulate, "handcoded", "--gui", "--time", "1"], capture_output=True, text=True,
        env={**os.environ, "DISPLAY": display}, timeout=120,
    )  # fmt: skip
    assert (done.returncode, done.stdout, done.stderr) == (1, "", f"Error: --gui: {message}\n")


@pytest.mark.slow  # a whole GIF drawn: about 9 s
def test_the_gif_draws_the_two_teams_in_their_two_colours():
    world = load_map("guard")
    config = SimConfig(time=4.0, roles=(10, 10))
    controller, trace = load_controller("handcoded-guard"), render.Trace()
    results = run_trials(controller, world, config, 0, 1, trace)
    obj = report(results, controller, world, config)
    files = dict(render.pictures(trace.arrays(), world, config, obj, {"gif": "a.gif"}))
    gif = Image.open(io.BytesIO(files["a.gif"]))
    gif.seek(gif.n_frames - 1)  # 4 time units: every vehicle still flying
    pixels = np.asarray(gif.convert("RGB")).reshape(-1, 3)
    for colour in render.ROLE_FLYING[:2]:  # raiders, guards: the PNG's and the window's
        rgb = tuple(int(colour[i : i + 2], 16) for i in (1, 3, 5))
        assert ((pixels == rgb).all(axis=1)).any(), colour
