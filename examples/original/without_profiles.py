# No profiles at all: the defaults of spec §6 (preset hello/goodbye/puppeteer, a dim grey
# idle, no social behaviours, 5/5/5 minutes with empty maps); in the original's style.
# The original began with `from Core.Agent import *`; that is the only line that changes.
from yolo_robot.compat import *

agent = Agent("YOLO")
controlRef = agent.getControlRef()

agent.interact()
