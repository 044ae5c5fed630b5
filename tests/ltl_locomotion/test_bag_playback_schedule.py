"""Replay selection, timing under rate and pauses, remaps and keys, without ROS."""

import pytest

from ltl_locomotion.bag.exceptions import PlaybackArgumentError
from ltl_locomotion.bag.keyboard import PAUSE_TOGGLE, PLAY_NEXT, decode_keys
from ltl_locomotion.bag.playback_schedule import (
    PlaybackClock,
    PlaybackOptions,
    check_options,
    parse_remap,
    select_messages,
)
from ltl_locomotion.bag.reader import RawBagMessage

SECOND_NS = 1_000_000_000


def _messages():
    # 0..9 s on /a, and /b at 0.5 s steps, deliberately out of log-time order in the file.
    messages = [RawBagMessage("/a", "std_msgs/msg/String", k * SECOND_NS, 0, k, b"a") for k in range(10)]
    messages += [RawBagMessage("/b", "std_msgs/msg/String", k * SECOND_NS + SECOND_NS // 2, 0, 10 + k,
                               b"b") for k in range(10)]
    return messages


def test_selection_sorts_by_log_time_and_applies_offset_and_duration():
    selected, start_ns = select_messages(_messages(), PlaybackOptions(start_offset_s=2.0, playback_duration_s=3.0))
    assert start_ns == 2 * SECOND_NS
    times = [m.log_time_ns for m in selected]
    assert times == sorted(times)
    assert times[0] == 2 * SECOND_NS and times[-1] == 5 * SECOND_NS


def test_selection_by_topics_and_exclude_regex():
    only_a, _ = select_messages(_messages(), PlaybackOptions(topics=("/a",)))
    not_b, _ = select_messages(_messages(), PlaybackOptions(exclude_regex="^/b$"))
    assert {m.topic for m in only_a} == {"/a"} == {m.topic for m in not_b}


def test_clock_rate_and_pause_shift_due_times():
    clock = PlaybackClock(rate=2.0, bag_anchor_ns=0, wall_anchor_s=100.0)
    assert clock.wall_time_s(4 * SECOND_NS) == pytest.approx(102.0)
    clock.pause(101.0)  # bag time frozen at 2 s
    assert clock.bag_time_ns(150.0) == 2 * SECOND_NS
    assert clock.wall_time_s(4 * SECOND_NS) == float("inf")
    clock.resume(110.0)
    assert clock.wall_time_s(4 * SECOND_NS) == pytest.approx(111.0)


def test_step_while_paused_moves_bag_time_to_the_stepped_message():
    clock = PlaybackClock(rate=1.0, bag_anchor_ns=0, wall_anchor_s=0.0, paused=True)
    clock.jump_to(3 * SECOND_NS, 5.0)
    clock.resume(7.0)
    assert clock.wall_time_s(4 * SECOND_NS) == pytest.approx(8.0)


def test_remap_parsing_and_errors():
    assert parse_remap("joint_states:=/replay/joint_states") == ("/joint_states", "/replay/joint_states")
    with pytest.raises(PlaybackArgumentError, match=r"--remap '/a=/b': must be FROM:=TO"):
        parse_remap("/a=/b")
    with pytest.raises(PlaybackArgumentError, match=r"'/b c' is not a valid topic name"):
        parse_remap("/a:=/b c")


@pytest.mark.parametrize(
    "options, text",
    [
        (PlaybackOptions(rate=0.0), r"--rate '0.0': must be > 0"),
        (PlaybackOptions(exclude_regex="(["), r"--exclude-topics '\(\[': is not a valid regular expression"),
        (PlaybackOptions(clock_hz=-1.0), r"--clock '-1.0': must be > 0 Hz"),
        (PlaybackOptions(playback_duration_s=0.0), r"--playback-duration '0.0': must be > 0 s"),
    ],
)
def test_bad_options_name_the_option_and_value(options, text):
    with pytest.raises(PlaybackArgumentError, match=text):
        check_options(options)


def test_keys_space_and_right_arrow():
    assert decode_keys(b" \x1b[Cx\x1b[D ") == [PAUSE_TOGGLE, PLAY_NEXT, PAUSE_TOGGLE]
