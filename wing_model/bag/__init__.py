# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
MCAP bags in rosbag2 layout: write, read, inspect, recover (ROS-free; play lives in ``play``).

Public API::

    iter_messages(bag_path, topics=None)
        -> (topic, type_name, log_time_ns, publish_time_ns, raw_cdr)
    bag_info(path) -> BagInfo
    format_info(BagInfo) -> str
    recover(src, out)
    BagWriter(dir)
    deserialize(type_name, raw_cdr)
    recorder_command(output, ...)
"""

from wing_model.bag.info import format_info, recover
from wing_model.bag.launch import recorder_command
from wing_model.bag.reader import bag_info, BagInfo, deserialize, iter_messages, message_class
from wing_model.bag.writer import BagWriter

__all__ = [
    'BagInfo',
    'BagWriter',
    'bag_info',
    'deserialize',
    'format_info',
    'iter_messages',
    'message_class',
    'recorder_command',
    'recover',
]
