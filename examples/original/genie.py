# The Genie (spec §7): blue, spinning circles, a red flash to call; in the original's style.
# The original began with `from Core.Agent import *`; that is the only line that changes.
from yolo_robot.compat import *

agent = Agent("YOLO")
controlRef = agent.getControlRef()

mainColor = Color(rgb=(0.0, 0.4, 1.0))
white = Color(rgb=(1.0, 1.0, 1.0))
red = Color(rgb=(1.0, 0.0, 0.0))
black = Color(rgb=(0.0, 0.0, 0.0))

helloBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseIn(controlRef, mainColor, ColorBrightness.MEDIUM, 1, 5.0, white)])
goodbyeBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseOut(controlRef, mainColor, ColorBrightness.LOW, 1, 5.0, black)])
puppeteerBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, mainColor, ColorBrightness.HIGH, 3, 1.0, white)])

behaviorList = []
behaviorList.append(BlinkBehaviorInstant(controlRef, mainColor, ColorBrightness.HIGH, 1, 1.0, white))
behaviorList.append(BlinkBehaviorEaseOut(controlRef, mainColor, ColorBrightness.LOW, 1, 1.0, black))
idleBehavior = ComposedBehavior(controlRef, behaviorList)

genieGeneralProfile = GeneralProfile("GenieGeneral", helloBehavior, goodbyeBehavior, puppeteerBehavior, idleBehavior, 1.0)

attentionCallBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, mainColor, ColorBrightness.HIGH, 5, 0.5, red)])
spinBehavior = ComposedBehavior(controlRef, [MoveBehaviorCircle(controlRef, 180, MovementDirection.FORWARD, 5, 3.0)])

genieSocialProfile = SocialProfile("GenieSocial", attentionCallBehavior, 15.0, [spinBehavior])

behaviorList = []
behaviorList.append(MoveBehaviorCircle(controlRef, 180, MovementDirection.FORWARD, 5, 3.0))
behaviorList.append(BlinkBehaviorEaseOut(controlRef, mainColor, ColorBrightness.LOW, 1, 5.0, black))
wishBehavior = ComposedBehavior(controlRef, behaviorList)

creativityDict = {e: wishBehavior for e in map(int, ShapeType)}

genieCreativityProfile = CreativityProfile("GenieCreativity",
    5.1, creativityDict, StoryArcBehaviorType.MIRROR,
    5.1, creativityDict, StoryArcBehaviorType.MIRROR,
    5.1, creativityDict, StoryArcBehaviorType.MIRROR)

agent.interact(generalProfile=genieGeneralProfile, socialProfile=genieSocialProfile, creativityProfile=genieCreativityProfile)
