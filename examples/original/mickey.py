# Mickey (spec §7): red, circles when social, loops for every shape; in the original's style.
# The original began with `from Core.Agent import *`; that is the only line that changes.
from yolo_robot.compat import *

agent = Agent("YOLO")
controlRef = agent.getControlRef()

mainColor = Color(rgb=(1.0, 0.0, 0.0))
black = Color(rgb=(0.0, 0.0, 0.0))

# general profile
helloBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseIn(controlRef, mainColor, ColorBrightness.HIGH, 3, 2.0, black)])
goodbyeBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseOut(controlRef, mainColor, ColorBrightness.HIGH, 3, 2.0, black)])
puppeteerBehavior = ComposedBehavior(controlRef, [BlinkBehaviorInstant(controlRef, mainColor, ColorBrightness.HIGH, 0, 1.0, black)])
idleBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, mainColor, ColorBrightness.HIGH, 1, 2.0, black)])

mickeyGeneralProfile = GeneralProfile("MickeyGeneral", helloBehavior, goodbyeBehavior, puppeteerBehavior, idleBehavior, 1.0)

# social profile
attentionCallBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, mainColor, ColorBrightness.HIGH, 3, 3.0, black)])

behaviorList = []
behaviorList.append(BlinkBehaviorEaseInOut(controlRef, mainColor, ColorBrightness.HIGH, 1, 4.5, black))
behaviorList.append(MoveBehaviorCircle(controlRef, 90, MovementDirection.FORWARD, 3, 1.5))
socialBehavior1 = ComposedBehavior(controlRef, behaviorList)

behaviorList = []
behaviorList.append(BlinkBehaviorEaseInOut(controlRef, mainColor, ColorBrightness.HIGH, 1, 3.0, black))
socialBehavior2 = ComposedBehavior(controlRef, behaviorList)

mickeySocialProfile = SocialProfile("MickeySocial", attentionCallBehavior, 30.0, [socialBehavior1, socialBehavior2])

# creativity profile: the same answer for every shape
behaviorList = []
behaviorList.append(MoveBehaviorLoops(controlRef, 30, MovementDirection.FORWARD, 2, 1.5))
behaviorList.append(BlinkBehaviorEaseInOut(controlRef, mainColor, ColorBrightness.HIGH, 1, 3.0, black))
loopsBehavior = ComposedBehavior(controlRef, behaviorList)

allShapes = list(map(int, ShapeType))
creativityDict = {e: loopsBehavior for e in allShapes}

mickeyCreativityProfile = CreativityProfile("MickeyCreativity",
    3.1, creativityDict, StoryArcBehaviorType.MIRROR,
    5.1, creativityDict, StoryArcBehaviorType.CONTRAST,
    3.1, creativityDict, StoryArcBehaviorType.MIRROR)

agent.interact(generalProfile=mickeyGeneralProfile, socialProfile=mickeySocialProfile, creativityProfile=mickeyCreativityProfile)
