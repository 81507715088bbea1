# Barbie (spec §7): pink, circles when social, loops for every shape; in the original's style.
# The original began with `from Core.Agent import *`; that is the only line that changes.
from yolo_robot.compat import *

agent = Agent("YOLO")
controlRef = agent.getControlRef()

mainColor = Color(rgb=(1.0, 0.4, 0.6))
creativeColor = Color(rgb=(1.0, 0.3, 1.0))
black = Color(rgb=(0.0, 0.0, 0.0))

helloBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseIn(controlRef, mainColor, ColorBrightness.HIGH, 3, 2.0, black)])
goodbyeBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseOut(controlRef, mainColor, ColorBrightness.HIGH, 3, 2.0, black)])
puppeteerBehavior = ComposedBehavior(controlRef, [BlinkBehaviorInstant(controlRef, mainColor, ColorBrightness.HIGH, 0, 1.0, black)])
idleBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, mainColor, ColorBrightness.HIGH, 1, 2.0, black)])

barbieGeneralProfile = GeneralProfile("BarbieGeneral", helloBehavior, goodbyeBehavior, puppeteerBehavior, idleBehavior, 1.0)

attentionCallBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseOut(controlRef, mainColor, ColorBrightness.HIGH, 3, 1.0, black)])

behaviorList = []
behaviorList.append(BlinkBehaviorEaseInOut(controlRef, mainColor, ColorBrightness.HIGH, 1, 4.5, black))
behaviorList.append(MoveBehaviorCircle(controlRef, 90, MovementDirection.FORWARD, 3, 1.5))
socialBehavior1 = ComposedBehavior(controlRef, behaviorList)

barbieSocialProfile = SocialProfile("BarbieSocial", attentionCallBehavior, 30.0, [socialBehavior1])

behaviorList = []
behaviorList.append(MoveBehaviorLoops(controlRef, 30, MovementDirection.FORWARD, 2, 1.5))
behaviorList.append(BlinkBehaviorEaseInOut(controlRef, creativeColor, ColorBrightness.HIGH, 1, 3.0, black))
creativeBehavior = ComposedBehavior(controlRef, behaviorList)

creativityDict = {e: creativeBehavior for e in map(int, ShapeType)}

barbieCreativityProfile = CreativityProfile("BarbieCreativity",
    3.1, creativityDict, StoryArcBehaviorType.MIRROR,
    5.1, creativityDict, StoryArcBehaviorType.MIRROR,
    3.1, creativityDict, StoryArcBehaviorType.MIRROR)

agent.interact(generalProfile=barbieGeneralProfile, socialProfile=barbieSocialProfile, creativityProfile=barbieCreativityProfile)
