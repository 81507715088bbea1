"""A classroom of robots on one panel, over MQTT 5 (Mosquitto + paho-mqtt >= 2).

One laptop is the hub: it runs (or uses) a Mosquitto broker, collects every robot's log
without losing or duplicating a line, and shows all robots on one page. Each robot is an
MQTT client beside its session; the session never waits for the network.

Nothing here imports paho at import time: the engine and ``yolo-robot --help`` stay fast
and work without the ``hub`` extra (``pip install 'yolo-robot[hub]'``).
"""
