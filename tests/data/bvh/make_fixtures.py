#!/usr/bin/env python3
"""Writes the tiny BVH fixtures of tests/engine/bvh_fixtures_test.cpp into this folder.

Each bad_*.bvh breaks the minimal file in one way; the test table names the message and line
each must produce. Run it from anywhere after changing BASE: python3 make_fixtures.py
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))

# Line numbers in the comments are the ones the test expects.
BASE = [
    "HIERARCHY",                                                                  # 1
    "ROOT Hips",                                                                  # 2
    "{",                                                                          # 3
    "\tOFFSET 0 0 0",                                                             # 4
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",  # 5
    "\tJOINT Leg",                                                                # 6
    "\t{",                                                                        # 7
    "\t\tOFFSET 0 -10 0",                                                         # 8
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation",                               # 9
    "\t\tEnd Site",                                                               # 10
    "\t\t{",                                                                      # 11
    "\t\t\tOFFSET 0 -10 0",                                                       # 12
    "\t\t}",                                                                      # 13
    "\t}",                                                                        # 14
    "}",                                                                          # 15
    "MOTION",                                                                     # 16
    "Frames: 2",                                                                  # 17
    "Frame Time: 0.0333333",                                                      # 18
    "0 10 0 0 0 0 0 0 0",                                                         # 19
    "1 10 0 5 0 0 10 0 0",                                                        # 20
]


def variant(replace=None, delete=(), insert=None, cut_after=None):
    """BASE with 1-based line replacements, deletions, insertions (before a line) or a cut."""
    lines = list(BASE)
    for n, text in (replace or {}).items():
        lines[n - 1] = text
    for n, text in sorted((insert or {}).items(), reverse=True):
        lines.insert(n - 1, text)
    for n in sorted(delete, reverse=True):
        del lines[n - 1]
    if cut_after is not None:
        lines = lines[:cut_after]
    return "\n".join(lines) + "\n"


def write(name, text, binary=False):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(text if binary else text.encode("utf-8"))


def main():
    write("good_minimal.bvh", variant())
    # Everything the reader tolerates at once: BOM, CRLF, lowercase keywords, a brace on the
    # name's line, a name with a space, scientific notation and '+', header spacing, and no
    # final newline.
    good = variant(replace={2: "root Hips", 6: "\tjoint Left Leg {", 10: "\t\tend site",
                            17: "FRAMES:\t2", 18: "Frame Time :  0.0333333",
                            19: "0 1e1 0 0 0 0 0 0 0", 20: "+1 10 0 5.0E0 0 0 10 0 0"},
                   delete=[7])
    write("good_variants.bvh", "\ufeff" + good.replace("\n", "\r\n").rstrip("\r\n"))
    write("good_zero_frames.bvh", variant(replace={17: "Frames: 0"}, cut_after=18))

    write("bad_empty.bvh", "")
    write("bad_binary.bvh", b"\x00\x01\x02\x03 garbage \xff\xfe\x00\x10\n\x7f", binary=True)
    write("bad_not_bvh.bvh", "hello world\n")
    write("bad_missing_root.bvh", variant(replace={2: "JOINT Hips"}))
    write("bad_missing_open_brace.bvh", variant(delete=[7]))
    write("bad_unclosed_brace.bvh", variant(delete=[15]))
    write("bad_extra_brace.bvh", variant(insert={16: "}"}))
    write("bad_eof_in_hierarchy.bvh", variant(cut_after=9))
    write("bad_duplicate_name.bvh", variant(replace={6: "\tJOINT Hips"}))
    write("bad_no_name.bvh", variant(replace={6: "\tJOINT"}))
    write("bad_channels_count.bvh", variant(replace={9: "\t\tCHANNELS 7 Zrotation Xrotation Yrotation"}))
    write("bad_channels_fewer.bvh", variant(replace={9: "\t\tCHANNELS 4 Zrotation Xrotation Yrotation"}))
    write("bad_channels_more.bvh", variant(replace={9: "\t\tCHANNELS 2 Zrotation Xrotation Yrotation"}))
    write("bad_channel_name.bvh", variant(replace={9: "\t\tCHANNELS 3 Zrotation Wrotation Yrotation"}))
    write("bad_channel_repeat.bvh", variant(replace={9: "\t\tCHANNELS 3 Zrotation Xrotation Zrotation"}))
    write("bad_missing_offset.bvh", variant(delete=[8]))
    write("bad_second_offset.bvh", variant(insert={9: "\t\tOFFSET 1 2 3"}))
    write("bad_offset_short.bvh", variant(replace={8: "\t\tOFFSET 0 -10"}))
    write("bad_offset_nan.bvh", variant(replace={8: "\t\tOFFSET 0 nan 0"}))
    write("bad_end_site_channels.bvh", variant(insert={13: "\t\t\tCHANNELS 1 Xrotation"}))
    write("bad_end_not_site.bvh", variant(replace={10: "\t\tEnd Stie"}))
    write("bad_root_inside.bvh", variant(replace={6: "\tROOT Leg"}))
    write("bad_unexpected_token.bvh", variant(insert={9: "\t\tROTATION 1 2 3"}))
    write("bad_two_roots.bvh", variant(insert={16: "ROOT Other\n{\n\tOFFSET 0 0 0\n}"}))
    write("bad_no_motion.bvh", variant(cut_after=15))
    write("bad_frames_missing.bvh", variant(delete=[17]))
    write("bad_frames_value.bvh", variant(replace={17: "Frames: two"}))
    write("bad_frames_negative.bvh", variant(replace={17: "Frames: -2"}))
    write("bad_frame_time_zero.bvh", variant(replace={18: "Frame Time: 0"}))
    write("bad_frame_time_negative.bvh", variant(replace={18: "Frame Time: -0.0333333"}))
    write("bad_frame_time_nan.bvh", variant(replace={18: "Frame Time: nan"}))
    write("bad_no_channels.bvh", variant(replace={5: "\tCHANNELS 0", 9: "\t\tCHANNELS 0"}, cut_after=18))
    write("bad_row_short.bvh", variant(replace={20: "1 10 0 5 0 0 10 0"}))
    write("bad_row_long.bvh", variant(replace={19: "0 10 0 0 0 0 0 0 0 0"}))
    write("bad_truncated.bvh", variant(replace={17: "Frames: 3"}))
    write("bad_truncated_mid_row.bvh", variant(replace={20: "1 10 0 5"}).rstrip("\n"))
    write("bad_extra_rows.bvh", variant(replace={17: "Frames: 1"}))
    write("bad_value_nan.bvh", variant(replace={20: "1 10 0 5 nan 0 10 0 0"}))
    write("bad_value_inf.bvh", variant(replace={19: "0 10 0 0 0 -inf 0 0 0"}))
    write("bad_value_overflow.bvh", variant(replace={20: "1 10 0 5 0 0 1e400 0 0"}))
    write("bad_value_junk.bvh", variant(replace={20: "1 10 0 5 0 0 1.5x 0 0"}))


if __name__ == "__main__":
    main()
