# Bugs Bunny (spec §7): green hello, grey while held, orange carrots of light; original style.
# The original began with `from Core.Agent import *`; that is the only line that changes.
from yolo_robot.compat import *

agent = Agent("YOLO")
controlRef = agent.getControlRef()

green = Color(rgb=(0.0, 1.0, 0.0))
grey = Color(rgb=(0.05, 0.05, 0.05))
orange = Color(rgb=(1.0, 0.4, 0.0))
black = Color(rgb=(0.0, 0.0, 0.0))

helloBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, green, ColorBrightness.LOW, 2, 3.0, black)])
goodbyeBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, green, ColorBrightness.LOW, 2, 3.0, black)])
puppeteerBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, grey, ColorBrightness.LOW, 0, 1.0, black)])
idleBehavior = ComposedBehavior(controlRef, [BlinkBehaviorEaseInOut(controlRef, grey, ColorBrightness.LOW, 1, 2.0, orange)])

bugsGeneralProfile = GeneralProfile("BugsBunnyGeneral", helloBehavior, goodbyeBehavior, puppeteerBehavior, idleBehavior, 1.0)

attentionCallBehavior = ComposedBehavior(controlRef, [BlinkBehaviorInstant(controlRef, grey, ColorBrightness.HIGH, 4, 2.0, black)])

behaviorList = []
behaviorList.append(BlinkBehaviorEaseInOut(controlRef, grey, ColorBrightness.LOW, 1, 4.0, black))
behaviorList.append(MoveBehaviorStraight(controlRef, 30, MovementDirection.FORWARD, 2, 1.5))
socialBehavior1 = ComposedBehavior(controlRef, behaviorList)

behaviorList = []
behaviorList.append(BlinkBehaviorEaseInOut(controlRef, grey, ColorBrightness.LOW, 1, 4.0, black))
behaviorList.append(MoveBehaviorStraight(controlRef, 50, MovementDirection.FORWARD, 2, 1.5))
socialBehavior2 = ComposedBehavior(controlRef, behaviorList)

bugsSocialProfile = SocialProfile("BugsBunnySocial", attentionCallBehavior, 10.0, [socialBehavior1, socialBehavior2])

behaviorList = []
behaviorList.append(BlinkBehaviorInstant(controlRef, orange, ColorBrightness.HIGH, 2, 2.0, black))
behaviorList.append(MoveBehaviorCircle(controlRef, 50, MovementDirection.FORWARD, 2, 2.0))
risingBehavior = ComposedBehavior(controlRef, behaviorList)

behaviorList = []
behaviorList.append(BlinkBehaviorInstant(controlRef, orange, ColorBrightness.HIGH, 2, 2.0, black))
behaviorList.append(MoveBehaviorSpikes(controlRef, 80, MovementDirection.FORWARD, 3, 2.0))
climaxBehavior = ComposedBehavior(controlRef, behaviorList)

behaviorList = []
behaviorList.append(BlinkBehaviorInstant(controlRef, orange, ColorBrightness.HIGH, 2, 2.0, black))
behaviorList.append(MoveBehaviorCircle(controlRef, 30, MovementDirection.FORWARD, 2, 2.0))
fallingBehavior = ComposedBehavior(controlRef, behaviorList)

allShapes = list(map(int, ShapeType))
bugsCreativityProfile = CreativityProfile("BugsBunnyCreativity",
    3.1, {e: risingBehavior for e in allShapes}, StoryArcBehaviorType.MIRROR,
    5.1, {e: climaxBehavior for e in allShapes}, StoryArcBehaviorType.CONTRAST,
    3.1, {e: fallingBehavior for e in allShapes}, StoryArcBehaviorType.MIRROR)

agent.interact(generalProfile=bugsGeneralProfile, socialProfile=bugsSocialProfile, creativityProfile=bugsCreativityProfile)
