"""Exporting a saved run for the robotics world's tools: a ROS 2 bag in MCAP (Foxglove, PlotJuggler, ``ros2 bag``).

:func:`~auvtrack.export.mcap_writer.export_mcap` writes the bag of a run folder;
:mod:`~auvtrack.export.topics` says which topics a run has, :mod:`~auvtrack.export.frames` the
frames (NED and ENU, FRD and FLU: REP 103 and 105), :mod:`~auvtrack.export.msgdefs` the message
definitions and :mod:`~auvtrack.export.messages` their builders. ``mcap`` and ``mcap_ros2`` are
imported by :mod:`~auvtrack.export.mcap_writer` only.
"""
