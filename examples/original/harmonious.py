# The HARMONIOUS preset program (spec §6), in the style of the original scripts.
# The original began with `from Core.Agent import *`; that is the only line that changes.
from yolo_robot.compat import *

agent = Agent("YOLO")
controlRef = agent.getControlRef()

agent.interact(generalProfile="HARMONIOUS", socialProfile="HARMONIOUS", creativityProfile="HARMONIOUS")
