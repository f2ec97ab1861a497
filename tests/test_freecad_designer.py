"""Furniture as designers build it, in a real FreeCAD window under Xvfb: what they see is what
they get. One FreeCAD session (tests/freecad_scripts/designer_session.py) builds each piece
with FreeCAD's own tools, runs the workbench's commands on it and takes screenshots; the tests
read what it saw."""

import numpy as np
import pytest

from tests.freecad_scripts import support
from tests.freecad_scripts.support import pixels, share_not_white, share_yellow

pytestmark = [pytest.mark.freecad, pytest.mark.gui]


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    return support.gui_session("designer_session.py", tmp_path_factory, "designer", timeout=600)


def step(session, name):
    data, _ = session
    assert name in data, f"the session did not reach {name}: {data['steps']}"
    assert "error" not in data[name], data[name]["error"]
    return data[name]


def test_an_app_part_table_is_drawn_in_the_session_that_resizes_it(session):
    table = step(session, "app_part_table")
    assert table["made"] == 1
    assert table["labels"] == [f"{n}_resized" for n in ("Top", "Leg1", "Leg2", "Leg3", "Leg4")]
    for part in table["parts"]:
        assert part["mode"] and part["visible"] and part["shown"], part
    assert table["driver_visible"] is False and table["container_visible"] is True
    top = table["boxes"][0]
    assert top[1][0] - top[0][0] == pytest.approx(2000.0, abs=1e-6)
    shots = {k: pixels(v) for k, v in table["screenshots"].items()}
    for name, image in shots.items():
        assert share_not_white(image) > 0.05, f"{name}: the view is (nearly) empty"
    assert not np.array_equal(shots["before"], shots["after"])


def test_show_slabs_on_an_app_part_result_draws_its_slabs(session):
    table = step(session, "app_part_table")
    assert table["show_slabs"] == "X"
    assert share_yellow(pixels(table["screenshots"]["slabs"])) > 0.01
    assert share_yellow(pixels(table["screenshots"]["after"])) < 0.001  # none before the toggle


def test_a_bench_of_one_leg_and_three_links_keeps_four_legs_and_both_rails(session):
    bench = step(session, "linked_bench")
    assert sorted(bench["part_names"]) == sorted(["Seat", "Leg", "Leg001", "Leg002", "Leg003", "Rail",
                                                   "Rail (Mirrored)"])
    assert len(bench["labels"]) == 7 and all(p["mode"] and p["shown"] for p in bench["parts"])
    boxes = dict(zip(bench["part_names"], bench["boxes"]))
    # the legs stay 50 mm square, at the corners of the 1800 mm seat
    legs = sorted([round(boxes[n][0][0], 6), round(boxes[n][1][0], 6)] for n in bench["part_names"]
                  if n.startswith("Leg"))
    assert np.allclose(legs, [[60.0, 110.0]] * 2 + [[1690.0, 1740.0]] * 2, rtol=0, atol=1e-6)
    assert boxes["Seat"][1][0] - boxes["Seat"][0][0] == pytest.approx(1800.0, abs=1e-6)
    # the rails grow between the legs, one in front and its mirror at the back
    front, back = boxes["Rail"], boxes["Rail (Mirrored)"]
    for rail in (front, back):
        assert [rail[0][0], rail[1][0]] == pytest.approx([110.0, 1690.0], abs=1e-6)
    assert front[1][1] < back[0][1]


def test_the_linked_bench_exports_every_part_and_counts_them(session):
    bench = step(session, "linked_bench")
    assert len(bench["files"]) == 7
    counts = {name: quantity for name, quantity, _ in bench["cutlist"]}
    assert counts.get("Leg") == 4, bench["cutlist"]
    assert sum(q for n, q, _ in bench["cutlist"] if n.startswith("Rail")) == 2, bench["cutlist"]
    shots = [pixels(p) for p in bench["screenshots"].values()]
    assert all(share_not_white(s) > 0.03 for s in shots)


def test_the_designer_session_reports_no_traceback(session):
    data, _ = session
    for bad in ("Traceback", "Recompute failed"):
        assert bad not in data["report"], data["report"]


def test_a_bookcase_with_shelves_at_computed_heights_changes_height(session):
    case = step(session, "bookcase")
    heights = sorted(case["shelves"].values())
    assert any(abs(z - round(z)) > 1e-3 for z in heights)  # 361.8, 714.6...: not round
    assert case["status"].startswith("OK"), case["status"]
    boxes = case["boxes"]
    assert boxes["Side"][1][2] - boxes["Side"][0][2] == pytest.approx(2200.0, abs=1e-6)
    # the gaps between boards take the 400 mm by their lengths, the boards keep their 18 mm:
    # a shelf rises by its gaps' share below it (the shelves are a row at one pitch kept
    # regular, its gaps growing alike: the same here, to the 1e-5 mm the row is measured to)
    board, shelves = 18.0, sorted(case["shelves"], key=case["shelves"].get)
    gaps = 1800.0 - board * (2 + len(shelves))
    for k, label in enumerate(shelves):
        lo, hi = boxes[label][0][2], boxes[label][1][2]
        assert hi - lo == pytest.approx(board, abs=1e-6)
        below = case["shelves"][label] - board * (k + 1)
        assert lo == pytest.approx(case["shelves"][label] + 400.0 * below / gaps, abs=1e-5)
    before, after = (pixels(p) for p in case["screenshots"].values())
    assert share_not_white(before) > 0.03 and share_not_white(after) > 0.03


def test_a_panel_with_blind_holes_changes_thickness(session):
    panel = step(session, "hole_panel")
    for edit in panel["thicknesses"]:
        assert edit["got"] == pytest.approx(edit["asked"], abs=1e-6), edit
        assert edit["valid"] and edit["faces"] == panel["source_faces"], edit
        assert edit["status"].startswith("OK") and "Invalid" not in edit["state"], edit
    assert "Traceback" not in panel["report"] and "Recompute failed" not in panel["report"]
    assert share_yellow(pixels(panel["screenshot"])) > 0.005


def test_a_document_saved_without_the_workbench_works_again_with_it(session):
    trip = step(session, "round_trip")
    assert trip["plain_proxy"] == "None"  # what a FreeCAD without the workbench kept of it
    assert trip["proxy"] == "Resizable" and trip["view_proxy"] == "ViewProviderResizable"
    assert trip["part_proxies"] == ["ResizedPart"] * 5
    assert trip["part_views"] == ["ViewProviderResizedPart"] * 5
    assert trip["width"] == pytest.approx(1900.0, abs=1e-6) and trip["status"].startswith("OK")
    assert trip["top"][1][0] - trip["top"][0][0] == pytest.approx(1900.0, abs=1e-6)
    assert share_not_white(pixels(trip["screenshot"])) > 0.03


@pytest.mark.parametrize("kind", ["plain", "linked"])
def test_a_draft_array_of_slats_counts_each_slat_in_the_cut_list(session, kind):
    arrays = step(session, "draft_arrays")[kind]
    assert arrays["status"].startswith("OK"), arrays["status"]
    assert sorted(arrays["part_names"]) == ["Bearer", "Bearer001", "Slats"]  # the slat is the array's
    rows = {name: (quantity, dims, board) for name, quantity, dims, board in arrays["cutlist"]}
    quantity, dims, board = rows["Slats"]
    assert quantity == 10 and board, arrays["cutlist"]
    assert dims == pytest.approx([1500.0, 80.0, 22.0], abs=0.01)
    assert rows["Bearer"][0] == 2
    assert dict(zip(rows, arrays["cutlist_files"]))["Slats"] == [f"slats-{kind}-Slats.step"]  # one file, named once
    assert share_not_white(pixels(arrays["screenshot"])) > 0.03


def report_lines(text):
    return [line for line in text.splitlines() if line.strip()]


def test_a_refused_width_shows_the_real_size_and_says_so_in_one_line(session):
    data = step(session, "refusals")
    narrow = data["narrow"]
    assert narrow["width"] == pytest.approx(1400.0) and narrow["extent"] == pytest.approx(1400.0)
    assert narrow["parts_width"][1][0] - narrow["parts_width"][0][0] == pytest.approx(1400.0, abs=1e-6)
    line = "cannot make the Width 100 mm: it must stay above 190 mm (MinWidth; protected features take that much)"
    assert narrow["status"].startswith(f"Refused: {line}") and "\n" not in narrow["status"]
    assert "Invalid" not in narrow["state"] and "Touched" not in narrow["state"]
    assert line in narrow["status_bar"]
    (reported,) = report_lines(narrow["report"])
    assert line in reported and "Traceback" not in narrow["report"]
    window = pixels(data["screenshot"])
    assert share_not_white(window) > 0.05


def test_after_a_refusal_another_size_is_done_and_undone_in_one_step(session):
    data = step(session, "refusals")
    after, undone = data["after"], data["undone"]
    assert after["status"].startswith("OK") and after["width"] == pytest.approx(1400.0)
    assert after["extent"] == pytest.approx([1400.0, 900.0], abs=1e-6)
    assert undone["depth"] == pytest.approx(800.0) and undone["extent"] == pytest.approx(800.0, abs=1e-6)
    assert undone["width"] == pytest.approx(1400.0)


def test_a_hundred_km_table_is_refused_by_the_largest_size(session):
    huge = step(session, "refusals")["huge"]
    assert huge["status"].startswith("Refused: cannot make the Width 1e+08 mm: it must stay below 100000 mm")
    assert "Preferences" in huge["status"]
    assert huge["width"] == pytest.approx(1400.0) and huge["extent"] == pytest.approx(1400.0, abs=1e-6)
    assert len([line for line in report_lines(huge["report"]) if "cannot make" in line]) == 1


def test_refusals_follow_the_unit_schema(session):
    imperial = step(session, "refusals")["imperial"]
    # 100 mm typed under Imperial decimal; the minimum 190 mm is 7.48031 in
    assert "cannot make the Width 3.93701 in: it must stay above 7.48031 in" in imperial["status"]
    assert imperial["width"].endswith(" in")


def test_a_refused_variant_makes_no_object(session):
    varied = step(session, "refusals")["variants"]
    assert varied["labels"] == ["Table_resizable_wide"] and varied["tiny"] == []
    (line,) = [line for line in report_lines(varied["report"]) if "cannot make" in line]
    assert "Table_resizable_tiny: cannot make the Width 50 mm" in line and line.endswith("not made")


def test_make_resizable_says_what_it_made(session):
    made = step(session, "rough_edges")["made"]
    line = "Made Table_resizable: Width 1400 mm, Depth 800 mm, Height 750 mm, 5 parts."
    assert any(line in reported for reported in report_lines(made["report"])), made["report"]
    assert made["status_bar"].startswith(line)


def test_export_is_offered_for_results_only(session):
    export = step(session, "rough_edges")["export"]
    assert export == {"plain_box": False, "driver": True, "resized_part": True}


def test_a_file_name_without_an_extension_takes_the_chosen_filters(session):
    assert step(session, "rough_edges")["extensions"] == ["/tmp/table.step", "/tmp/table.3mf", "/tmp/table.stl"]


def test_deleting_an_app_part_resizable_leaves_no_orphan_parts(session):
    deleted = step(session, "rough_edges")["deleted"]
    assert not deleted["container_left"] and deleted["left"] == []
    assert deleted["origins"] == deleted["holders"]  # no origin left of the container either
    # what stays is the designer's own: the table and its parts, and the other box
    assert deleted["objects"] == sorted(["Table", "EdgeTop", "EdgeLeg1", "EdgeLeg2", "EdgeLeg3", "EdgeLeg4",
                                         "PlainBox"])
    assert deleted["source_visible"] is True
    # FreeCAD asks first, naming the resized parts that use it (they go with it)
    (asked,) = deleted["asked"]
    assert "EdgeTop_resized" in asked


def test_a_selected_stage_of_a_body_resizes_the_whole_body(session):
    stage = step(session, "rough_edges")["stage"]
    assert stage["source"] == "Desk" and stage["tip"] != "DeskLegs"
    assert stage["height"] == pytest.approx(740.0)  # the whole table, not its legs alone (710)
    assert "DeskLegs is a stage of the body Desk" in stage["report"]


def test_slab_lists_show_no_float_noise(session):
    edges = step(session, "rough_edges")
    assert edges["noise"] == "0"
    assert edges["slab_lines"] and not any("e-" in line for line in edges["slab_lines"])


def length_x(box):
    return box[1][0] - box[0][0]


def test_a_part_marked_rigid_keeps_its_size_and_moves(session):
    controls = step(session, "designer_controls")
    assert controls["kept_mode"] == "never"
    never = controls["never"]
    assert never["status"].startswith("OK") and never["stretch"] == ["Bench/BenchRail=never"]
    boxes = never["boxes"]
    assert length_x(boxes["Seat"]) == pytest.approx(1800.0, abs=1e-6)
    assert length_x(boxes["Rail (Mirrored)"]) == pytest.approx(1580.0, abs=1e-6)  # stretched with the seat
    assert length_x(boxes["Rail"]) == pytest.approx(1180.0, abs=1e-6)  # kept, and centred with the map
    assert (boxes["Rail"][0][0] + boxes["Rail"][1][0]) / 2 == pytest.approx(900.0, abs=1e-6)


def test_the_change_report_says_which_parts_grew_moved_and_kept(session):
    never = step(session, "designer_controls")["never"]
    changes = dict(line.split(": ", 1) for line in never["changes"])
    assert set(changes["grew"].split(", ")) == {"Seat", "Rail (Mirrored)"}
    assert set(changes["moved, keeping their size"].split(", ")) == {"Leg001", "Leg003", "Rail"}
    assert set(changes["kept their size and place"].split(", ")) == {"Leg", "Leg002"}
    (line,) = [l for l in report_lines(never["report"]) if "grew:" in l]
    assert "Bench_resizable: grew:" in line


def test_only_the_seat_stretches_when_it_alone_is_set_to_only(session):
    only = step(session, "designer_controls")["only"]
    assert only["stretch"] == ["Bench/BenchSeat=only"]
    assert only["modes"]["Seat"] == "only" and only["modes"]["Rail"] == "auto"
    boxes = only["boxes"]
    assert length_x(boxes["Seat"]) == pytest.approx(1800.0, abs=1e-6)
    for rail in ("Rail", "Rail (Mirrored)"):
        assert length_x(boxes[rail]) == pytest.approx(1180.0, abs=1e-6)


def test_the_source_shows_as_a_ghost_over_the_result(session):
    controls = step(session, "designer_controls")
    assert controls["ghost_nodes"] > 0 and controls["ghost_off"] == 0
    plain, ghost = (pixels(p) for p in (controls["screenshots"]["plain"], controls["screenshots"]["ghost"]))
    assert plain.shape == ghost.shape and not np.array_equal(plain, ghost)
