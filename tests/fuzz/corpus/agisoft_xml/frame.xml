<?xml version="1.0"?><frame version="1.2.0"><cameras><camera camera_id="0"><photo path="../../../images/a.jpg"/></camera></cameras></frame>
