<?xml version="1.0" ?>
<!-- An empty QtTesting playback. ParaView plays it after the startup Python
     script has run, and the exit option then quits the application normally,
     so a crash during shutdown shows up in the exit status. -->
<pqevents>
</pqevents>
