# Hello World, the smallest YOLO character (spec §7), in the style of the original scripts.
# The original began with `from Core.Agent import *`; that is the only line that changes.
from yolo_robot.compat import *

agent = Agent("YOLO")
controlRef = agent.getControlRef()

white = Color(rgb=(1.0, 1.0, 1.0))

helloBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, white, ColorBrightness.LOW, 2, 2.0, white)])
goodbyeBehavior = ComposedBehavior(controlRef, [])
puppeteerBehavior = ComposedBehavior(controlRef, [])
idleBehavior = ComposedBehavior(controlRef, [])

helloWorldGeneralProfile = GeneralProfile("HelloWorldGeneral", helloBehavior, goodbyeBehavior, puppeteerBehavior, idleBehavior, 1.0)

agent.interact(generalProfile=helloWorldGeneralProfile)
