# The NEUTRAL preset program (spec §6): white, no social behaviours; original style.
# The original began with `from Core.Agent import *`; that is the only line that changes.
from yolo_robot.compat import *

agent = Agent("YOLO")
controlRef = agent.getControlRef()

agent.interact(generalProfile="NEUTRAL", creativityProfile="NEUTRAL")
